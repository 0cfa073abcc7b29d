// crossray report ENTRY.json|DIR... -o PAGE.html: the regression run's HTML page. Each
// regression test (tools/regression-test) leaves a report entry, report-entry.json, beside
// its render; this command gathers them into the page `check --report` writes
// (image/html_report.hpp), with the run's metadata from the renders' headers. Entry format:
// docs/references.md, "The report".
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/render_output.hpp"
#include "image/compare.hpp"
#include "image/html_report.hpp"
#include "image/image_io.hpp"
#include "input/file_read.hpp"
#include "math/errors.hpp"
#include "math/input_files.hpp"
#include "version.hpp"

namespace crossray::cli {

namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxEntryBytes = 1u << 20;  // an entry is a few hundred bytes
constexpr const char* kEntryName = "report-entry.json";

ReportStatus statusFromName(const std::string& name, const std::string& file) {
  if (name == "pass") return ReportStatus::Pass;
  if (name == "warning") return ReportStatus::Warning;
  if (name == "failure") return ReportStatus::Failure;
  if (name == "error") return ReportStatus::Error;
  throw InputError(file + ": status must be pass, warning, failure or error, got '" + name + "'");
}

// The text of a header attribute crossray writes as a string ("" when absent).
std::string textAttribute(const Image& image, const char* name) {
  const Attribute* a = image.findAttribute(name);
  const std::string* text = a ? std::get_if<std::string>(&a->value) : nullptr;
  return text ? *text : std::string();
}

// What the renders of the run record about it (their EXR headers): the values of each of
// crossray:gitCommit, crossray:embreeIsa and crossray:libm, once each, in the order found.
struct RunRecord {
  std::vector<std::string> commits, embreeIsas, libms;
  void add(const Image& render) {
    const auto note = [](std::vector<std::string>& list, const std::string& value) {
      if (!value.empty() && std::find(list.begin(), list.end(), value) == list.end())
        list.push_back(value);
    };
    note(commits, textAttribute(render, "crossray:gitCommit"));
    note(embreeIsas, textAttribute(render, "crossray:embreeIsa"));
    note(libms, textAttribute(render, "crossray:libm"));
  }
};

std::string joined(const std::vector<std::string>& values) {
  std::string out;
  for (const std::string& v : values) out += (out.empty() ? "" : ", ") + v;
  return out;
}

fs::path entryPath(const fs::path& file, const nlohmann::json& path) {
  fs::path p = path.get<std::string>();
  return fs::absolute(p.is_relative() ? file.parent_path() / p : p);
}

// Reads one entry. A missing or unreadable image does not lose the entry: the page says
// which image is missing and why.
ReportEntry readEntry(const fs::path& file, RunRecord& record) {
  const std::string text = readFileLimited(file.string(), kMaxEntryBytes, "report entry");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not JSON: " + e.what());
  }
  ReportEntry entry;
  try {
    entry.title = j.at("title").get<std::string>();
    entry.status = statusFromName(j.at("status").get<std::string>(), file.string());
    entry.severity = j.value("severity", 0.0);
    entry.message = j.value("message", std::string());
    for (const auto& m : j.value("metrics", nlohmann::json::array())) {
      entry.metrics.push_back({m.at("name").get<std::string>(), m.at("value").get<std::string>(),
                               m.value("bad", false)});
    }
    for (const auto& im : j.value("images", nlohmann::json::array())) {
      ReportImage image;
      image.label = im.at("label").get<std::string>();
      image.flip = im.value("flip", std::string());
      const std::string kind = im.value("kind", std::string("render"));
      if (kind != "render" && kind != "display" && kind != "log-heat") {
        throw InputError(file.string() + ": image '" + image.label +
                         "': kind must be render, display or log-heat, got '" + kind + "'");
      }
      const nlohmann::json paths = kind == "log-heat" ? im.at("paths") : nlohmann::json();
      if (kind == "log-heat" && (!paths.is_array() || paths.size() != 2)) {
        throw InputError(file.string() + ": image '" + image.label +
                         "': paths must name two images");
      }
      try {
        if (kind == "log-heat") {
          // |A - B| over the beauty layer, log scale over the 6 decades below 1.
          const std::string a = entryPath(file, paths[0]).string();
          const std::string b = entryPath(file, paths[1]).string();
          const std::vector<std::string> rgb = {"R", "G", "B"};
          const Image imageA = readImage(a), imageB = readImage(b);
          const CompareResult c = compareImages(imageA, imageB, CompareOptions{rgb});
          if (c.status == CompareStatus::Mismatch)
            throw InputError(a + " and " + b + " differ in size or channels");
          image.image = heatMapImage(imageA, imageB, rgb, 1.0, HeatMapScale::Log);
          image.displayValues = true;
        } else {
          image.sourceFile = entryPath(file, im.at("path")).string();
          image.image = readImage(image.sourceFile);
          image.displayValues = kind == "display";
          if (im.value("run", false)) {
            record.add(image.image);
            const std::string line = textAttribute(image.image, "crossray:commandLine");
            if (!line.empty()) entry.metrics.push_back({"command line", line, false});
          }
        }
        entry.images.push_back(std::move(image));
      } catch (const InputError& e) {
        entry.message += (entry.message.empty() ? "" : "\n") + image.label + ": " + e.what();
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  return entry;
}

// The entry files named on the command line: files as given, folders searched for
// report-entry.json (in a stable order, so the page does not depend on the file system).
std::vector<fs::path> entryFiles(const std::vector<std::string>& arguments) {
  std::vector<fs::path> files;
  for (const std::string& a : arguments) {
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(
               a, fs::directory_options::skip_permission_denied, ec);
           !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (it->is_regular_file() && it->path().filename() == kEntryName)
          found.push_back(it->path());
      }
      if (ec) throw InputError(a + ": cannot list the folder: " + ec.message());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(a, ec)) {
      requireRegularFile(a, a);  // a FIFO or device would block the read
      files.emplace_back(a);
    } else {
      throw InputError(a + ": no such file or folder");
    }
  }
  return files;
}

}  // namespace

int runReport(int argc, char** argv) {
  Args args("report", "crossray report ENTRY.json|FOLDER... -o PAGE.html [options]",
            "Gathers report entries (report-entry.json, which every regression test leaves\n"
            "beside its render; folders are searched for them) into one HTML page with its\n"
            "images in PAGE-files/ beside it (relative links only: the folder can be moved):\n"
            "the run's metadata (commit, Embree ISA and libm as the renders record them, date,\n"
            "command line, CPU), then per entry its images (click to flip between render and\n"
            "reference, wheel to zoom, links to the full-size PNGs and EXRs), heat maps, the\n"
            "metrics and the verdict, worst first, with a failures-only filter. The page\n"
            "`check --report` writes is the same. See docs/references.md.\n\n"
            "Exit codes: 0 written, 1 usage error, 2 a bad entry or no entries, 3 the page could\n"
            "not be written.",
            {
                {"output", "PAGE.html", "the page to write (required)"},
                {"title", "TEXT", "the page's title (default \"crossray regression run\")"},
            });
  if (!args.parse(argc, argv)) return kExitSuccess;
  const auto output = args.value("output");
  if (!output) throw UsageError("report: -o PAGE.html is required");
  if (args.positionals().empty()) throw UsageError("report: expected report entries or folders");
  const std::vector<fs::path> files = entryFiles(args.positionals());
  if (files.empty())
    throw InputError("report: no " + std::string(kEntryName) + " in the folders given");
  std::vector<ReportEntry> entries;
  RunRecord record;
  for (const fs::path& f : files) entries.push_back(readEntry(f, record));
  // The renders' own record of the run first; this binary's commit only when none has one.
  std::vector<ReportField> metadata = reportRunMetadata(
      record.commits.empty() ? std::string(kGitCommit) + " (this crossray)"
                             : joined(record.commits) + " (recorded in the renders)",
      commandLine("report", argc, argv));
  if (!record.embreeIsas.empty())
    metadata.push_back({"Embree ISA (recorded in the renders)", joined(record.embreeIsas)});
  if (!record.libms.empty())
    metadata.push_back({"libm (recorded in the renders)", joined(record.libms)});
  const std::size_t count = entries.size();
  writeHtmlReport(*output, args.value("title").value_or("crossray regression run"), metadata,
                  std::move(entries));
  std::cout << "report: " << *output << " (" << count << " entries)\n";
  return kExitSuccess;
}

}  // namespace crossray::cli
