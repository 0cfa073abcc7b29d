#include "image/html_report.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "image/image_io.hpp"
#include "input/base64.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

// The R, G, B (and A, else opaque) channels box-filtered by an integer factor so the width is
// at most maxWidth: every output pixel averages a whole block (clipped at the right and
// bottom edges), so a thumbnail never aliases the render it stands for.
Image shrinkBeauty(const Image& image, int maxWidth) {
  const ImageChannel* channels[4] = {image.findChannel("R"), image.findChannel("G"),
                                     image.findChannel("B"), image.findChannel("A")};
  if (!channels[0] || !channels[1] || !channels[2])
    throw InputError("report: an image without R, G and B channels");
  const int factor = std::max(1, (image.width() + maxWidth - 1) / std::max(1, maxWidth));
  const int w = (image.width() + factor - 1) / factor, h = (image.height() + factor - 1) / factor;
  Image small(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      Vec4 sum(0.0);
      int n = 0;
      for (int yy = y * factor; yy < std::min(image.height(), (y + 1) * factor); ++yy) {
        for (int xx = x * factor; xx < std::min(image.width(), (x + 1) * factor); ++xx) {
          const std::size_t i = std::size_t(yy) * std::size_t(image.width()) + std::size_t(xx);
          for (int c = 0; c < 4; ++c) sum[c] += channels[c] ? double(channels[c]->values[i]) : 1.0;
          ++n;
        }
      }
      small.setBeauty(x, y, Vec4f(sum / double(n)));
    }
  }
  return small;
}

ReportImage thumbnail(const Image& image, const std::string& label, int maxWidth,
                      const char* view) {
  const Image small = shrinkBeauty(image, maxWidth);
  WriteOptions options;
  options.view = view;
  return {label, encodeDisplayPng(small, options), small.width(), small.height()};
}

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

int statusRank(ReportStatus s) {
  switch (s) {
    case ReportStatus::Error: return 0;
    case ReportStatus::Failure: return 1;
    case ReportStatus::Warning: return 2;
    case ReportStatus::Pass: return 3;
  }
  return 3;
}

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;margin:1.5em;background:#fafafa;color:#222}
h1{font-size:1.4em}h2{font-size:1.1em;margin:0 0 .4em 0}
section{background:#fff;border:1px solid #ccc;border-left:6px solid #888;padding:.8em 1em;margin:1em 0}
section.pass{border-left-color:#2a2}section.warning{border-left-color:#d90}
section.failure,section.error{border-left-color:#d22}
.status{font-weight:bold;text-transform:uppercase;margin-left:.6em}
.pass .status{color:#2a2}.warning .status{color:#d90}.failure .status,.error .status{color:#d22}
figure{display:inline-block;margin:0 1em .5em 0;vertical-align:top}
figure img{image-rendering:pixelated;border:1px solid #999;display:block}
figcaption{font-size:.85em;text-align:center}
table{border-collapse:collapse;margin:.4em 1.5em .4em 0;font-size:.85em;display:inline-table;vertical-align:top}
td,th{border:1px solid #ccc;padding:.15em .5em;text-align:right}th{background:#eee}
td.name{text-align:left}td.bad{background:#fdd;font-weight:bold}
pre{white-space:pre-wrap;background:#fee;padding:.5em})";

// Counts the images that decoded and records the result on <body> for the tests, and in
// the page for a reader.
constexpr const char* kImageCheck = R"(window.addEventListener('load',function(){
var imgs=document.images,ok=0,bad=0;
for(var i=0;i<imgs.length;i++){if(imgs[i].complete&&imgs[i].naturalWidth>0)ok++;else bad++;}
var b=document.body;b.dataset.imagesTotal=imgs.length;b.dataset.imagesLoaded=ok;b.dataset.imagesFailed=bad;
var p=document.getElementById('image-check');
p.textContent=ok+' of '+imgs.length+' images loaded'+(bad?' ('+bad+' failed)':'');});)";

}  // namespace

ReportImage renderThumbnail(const Image& image, const std::string& label, int maxWidth) {
  return thumbnail(image, label, maxWidth, "");
}

ReportImage displayValuesThumbnail(const Image& image, const std::string& label, int maxWidth) {
  return thumbnail(image, label, maxWidth, "Raw");
}

const char* reportStatusName(ReportStatus status) {
  switch (status) {
    case ReportStatus::Pass: return "pass";
    case ReportStatus::Warning: return "warning";
    case ReportStatus::Failure: return "failure";
    case ReportStatus::Error: return "error";
  }
  return "error";
}

std::string htmlReport(const std::string& title, std::vector<ReportEntry> entries) {
  std::stable_sort(entries.begin(), entries.end(), [](const ReportEntry& a, const ReportEntry& b) {
    return std::make_tuple(statusRank(a.status), -a.severity, a.title) <
           std::make_tuple(statusRank(b.status), -b.severity, b.title);
  });
  int counts[4] = {0, 0, 0, 0};
  for (const ReportEntry& e : entries) ++counts[3 - statusRank(e.status)];

  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
    << escapeHtml(title) << "</title>\n<style>" << kStyle << "</style>\n<script>" << kImageCheck
    << "</script></head>\n<body>\n<h1>" << escapeHtml(title) << "</h1>\n<p>" << entries.size()
    << " entries: " << counts[3] << " errors, " << counts[2] << " failures, " << counts[1]
    << " warnings, " << counts[0]
    << " passes; worst first. Thumbnails: linear renders through the OCIO display transform; heat "
       "maps as "
       "computed.</p>\n<p id=\"image-check\">images not checked yet</p>\n";
  for (const ReportEntry& e : entries) {
    const char* status = reportStatusName(e.status);
    o << "<section class=\"" << status << "\"><h2>" << escapeHtml(e.title)
      << "<span class=\"status\">" << status << "</span></h2>\n";
    if (!e.message.empty()) o << "<pre>" << escapeHtml(e.message) << "</pre>\n";
    for (const ReportImage& image : e.images) {
      o << "<figure><img alt=\"" << escapeHtml(image.label) << "\" width=\"" << image.width
        << "\" height=\"" << image.height << "\" src=\"data:image/png;base64,"
        << encodeBase64(image.png) << "\"><figcaption>" << escapeHtml(image.label)
        << "</figcaption></figure>\n";
    }
    if (!e.metrics.empty()) {
      o << "<div><table><tr><th>metric</th><th>value</th></tr>\n";
      for (const ReportMetric& m : e.metrics) {
        o << "<tr><td class=\"name\">" << escapeHtml(m.name) << "</td><td"
          << (m.bad ? " class=\"bad\"" : "") << ">" << escapeHtml(m.value) << "</td></tr>\n";
      }
      o << "</table>";
    } else {
      o << "<div>";
    }
    for (const ReportTable& t : e.tables) {
      o << "<table><caption>" << escapeHtml(t.caption) << "</caption><tr>";
      for (const std::string& h : t.header) o << "<th>" << escapeHtml(h) << "</th>";
      o << "</tr>\n";
      for (const std::vector<std::string>& row : t.rows) {
        o << "<tr>";
        for (const std::string& cell : row) o << "<td>" << escapeHtml(cell) << "</td>";
        o << "</tr>\n";
      }
      o << "</table>";
    }
    o << "</div></section>\n";
  }
  o << "</body></html>\n";
  return o.str();
}

void writeHtmlReport(const std::string& path, const std::string& title,
                     std::vector<ReportEntry> entries) {
  namespace fs = std::filesystem;
  const fs::path folder =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError("report '" + path + "': the folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw InputError("report '" + path + "' is a folder");
  const std::string html = htmlReport(title, std::move(entries));
  writeFileAtomically(path, std::vector<unsigned char>(html.begin(), html.end()));
}

}  // namespace crossray
