#include "image/html_report.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <tuple>

#include "image/image_io.hpp"
#include "math/errors.hpp"

namespace crossray {

namespace {

namespace fs = std::filesystem;

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// A relative path as a URL path: every byte but the unreserved ones (RFC 3986) and '/'
// percent-encoded, so '#', '?', '%' or a space in a file name still name the file.
std::string urlPath(const fs::path& relative) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : relative.generic_string()) {
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
        c == '.' || c == '_' || c == '~' || c == '/') {
      out += char(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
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

// The files of one image in the page's folder, as URL paths relative to the page.
struct ImageLinks {
  std::string png;       // what the page shows, full size
  std::string original;  // the EXR (or the source file), empty for a written heat map
};

// Writes an image's display PNG (and its EXR, or a copy of its source from outside the
// page's folder) into `stage` (the files folder under its temporary name), returning the
// links as they will be once `stage` is renamed to `filesName`.
ImageLinks writeImageFiles(const ReportImage& image, const std::string& stem, const fs::path& stage,
                           const std::string& filesName, const fs::path& pageFolder) {
  ImageLinks links;
  WriteOptions png;
  if (image.displayValues) png.view = "Raw";  // a heat map's colours are display values
  if (image.image.findChannel("A")) {
    writeImage((stage / (stem + ".png")).string(), image.image, png);
  } else {
    Image opaque = image.image;  // e.g. a PNG read back without alpha
    opaque.addChannel("A", 1.0f);
    writeImage((stage / (stem + ".png")).string(), opaque, png);
  }
  links.png = urlPath(fs::path(filesName) / (stem + ".png"));
  if (!image.sourceFile.empty()) {
    const fs::path source = fs::weakly_canonical(image.sourceFile);
    const fs::path inside = source.lexically_relative(fs::weakly_canonical(pageFolder));
    if (!inside.empty() && *inside.begin() != "..") {
      links.original = urlPath(inside);
    } else {
      const std::string name = stem + "-source" + source.extension().string();
      std::error_code ec;
      fs::copy_file(source, stage / name, ec);
      if (ec) throw RenderError("report: cannot copy " + source.string() + ": " + ec.message());
      links.original = urlPath(fs::path(filesName) / name);
    }
  } else if (!image.displayValues) {
    writeImage((stage / (stem + ".exr")).string(), image.image);
    links.original = urlPath(fs::path(filesName) / (stem + ".exr"));
  }
  return links;
}

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;margin:1.5em;background:#fafafa;color:#222}
h1{font-size:1.4em}h2{font-size:1.1em;margin:0 0 .4em 0}
section{background:#fff;border:1px solid #ccc;border-left:6px solid #888;padding:.8em 1em;margin:1em 0}
section.pass{border-left-color:#2a2}section.warning{border-left-color:#d90}
section.failure,section.error{border-left-color:#d22}
body.failures-only section.pass,body.failures-only section.warning{display:none}
.status{font-weight:bold;text-transform:uppercase;margin-left:.6em}
.pass .status{color:#2a2}.warning .status{color:#d90}.failure .status,.error .status{color:#d22}
#controls{position:sticky;top:0;background:#fafafa;padding:.4em 0;z-index:1}
figure{display:inline-block;margin:0 1em .5em 0;vertical-align:top}
.frame{display:inline-block;max-width:90vw;max-height:80vh;overflow:auto;border:1px solid #999}
.frame img{image-rendering:pixelated;display:block;cursor:pointer}
figure[data-zoom="0"] .frame img{max-width:320px;height:auto}
figcaption{font-size:.85em;max-width:340px}summary{cursor:pointer;color:#555}
.variant.current{font-weight:bold}.pixel{color:#555;margin-left:.4em}
table{border-collapse:collapse;margin:.4em 1.5em .4em 0;font-size:.85em;display:inline-table;vertical-align:top}
td,th{border:1px solid #ccc;padding:.15em .5em;text-align:right}th{background:#eee}
td.name,#run-metadata td,#run-metadata th{text-align:left}td.bad{background:#fdd;font-weight:bold}
pre{white-space:pre-wrap;background:#fee;padding:.5em})";

// The image check (counts recorded on <body> for the tests and in the page for a reader),
// flipping, zoom, the pixel under the pointer and the failures-only filter.
constexpr const char* kScript = R"(var zooms=[0,1,2,4,8,16,32];
function scaleOf(img){return img.naturalWidth?img.clientWidth/img.naturalWidth:1;}
function setZoom(fig,z,e){var img=fig.querySelector('img'),frame=fig.querySelector('.frame');
var before=scaleOf(img),px=0,py=0,fx=0,fy=0;
if(e){var r=frame.getBoundingClientRect();fx=e.clientX-r.left;fy=e.clientY-r.top;
px=(frame.scrollLeft+fx)/before;py=(frame.scrollTop+fy)/before;}
fig.dataset.zoom=z;img.style.width=z?img.naturalWidth*z+'px':'';img.style.height=z?img.naturalHeight*z+'px':'';
if(e){var after=scaleOf(img);frame.scrollLeft=px*after-fx;frame.scrollTop=py*after-fy;}}
function flip(fig){var v=fig.querySelectorAll('.variant');if(v.length<2)return;
var img=fig.querySelector('img'),i=(+img.dataset.index+1)%v.length;
v[+img.dataset.index].classList.remove('current');v[i].classList.add('current');
img.dataset.index=i;img.src=v[i].dataset.src;img.alt=v[i].dataset.label;
fig.querySelector('.label').textContent=v[i].dataset.label;}
function showFailuresOnly(on){document.body.classList.toggle('failures-only',on);
var s=document.querySelectorAll('section'),shown=0;
for(var i=0;i<s.length;i++)if(getComputedStyle(s[i]).display!='none')shown++;
document.getElementById('shown').textContent=shown+' of '+s.length+' entries shown';}
window.addEventListener('load',function(){
var imgs=document.images,ok=0,bad=0;
for(var i=0;i<imgs.length;i++){if(imgs[i].complete&&imgs[i].naturalWidth>0)ok++;else bad++;}
var b=document.body;b.dataset.imagesTotal=imgs.length;b.dataset.imagesLoaded=ok;b.dataset.imagesFailed=bad;
document.getElementById('image-check').textContent=ok+' of '+imgs.length+' images loaded'+(bad?' ('+bad+' failed)':'');
document.querySelectorAll('figure.view').forEach(function(fig){
var img=fig.querySelector('img'),frame=fig.querySelector('.frame'),pixel=fig.querySelector('.pixel');
img.addEventListener('click',function(){flip(fig);});
img.addEventListener('load',function(){setZoom(fig,+fig.dataset.zoom);});
frame.addEventListener('wheel',function(e){
var k=zooms.indexOf(+fig.dataset.zoom)+(e.deltaY<0?1:-1);
if(k<0||k>=zooms.length)return;e.preventDefault();setZoom(fig,zooms[k],e);});
img.addEventListener('mousemove',function(e){var s=scaleOf(img);
pixel.textContent='pixel ('+Math.floor(e.offsetX/s)+', '+Math.floor(e.offsetY/s)+')';});
img.addEventListener('mouseleave',function(){pixel.textContent='';});});
var zoom=document.getElementById('zoom');zoom.addEventListener('change',function(){
document.querySelectorAll('figure.view').forEach(function(fig){setZoom(fig,+zoom.value);});});
var only=document.getElementById('failures-only');only.addEventListener('change',function(){showFailuresOnly(only.checked);});
showFailuresOnly(only.checked);});)";

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) break;
    const std::size_t start = line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? "unknown" : line.substr(start);
  }
  return "unknown";
}

}  // namespace

const char* reportStatusName(ReportStatus status) {
  switch (status) {
    case ReportStatus::Pass: return "pass";
    case ReportStatus::Warning: return "warning";
    case ReportStatus::Failure: return "failure";
    case ReportStatus::Error: return "error";
  }
  return "error";
}

std::vector<ReportField> reportRunMetadata(const std::string& commit,
                                           const std::string& commandLine) {
  return {{"commit", commit},
          {"date", utcNow()},
          {"command line", commandLine},
          {"CPU", cpuModel()},
          {"hardware threads", std::to_string(std::thread::hardware_concurrency())}};
}

std::string reportFilesFolder(const std::string& pagePath) {
  const fs::path page(pagePath);
  return (page.parent_path() / (page.stem().string() + "-files")).string();
}

void writeHtmlReport(const std::string& path, const std::string& title,
                     const std::vector<ReportField>& metadata, std::vector<ReportEntry> entries) {
  const fs::path folder =
      fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError("report '" + path + "': the folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(path, ec)) throw InputError("report '" + path + "' is a folder");
  std::stable_sort(entries.begin(), entries.end(), [](const ReportEntry& a, const ReportEntry& b) {
    return std::make_tuple(statusRank(a.status), -a.severity, a.title) <
           std::make_tuple(statusRank(b.status), -b.severity, b.title);
  });
  int counts[4] = {0, 0, 0, 0};
  for (const ReportEntry& e : entries) ++counts[3 - statusRank(e.status)];

  const fs::path files = reportFilesFolder(path);
  const std::string filesName = files.filename().string();
  const fs::path stage = files.string() + ".partial";
  fs::remove_all(stage, ec);
  if (!fs::create_directory(stage, ec))
    throw RenderError("report: cannot create " + stage.string() + ": " + ec.message());

  std::ostringstream o;
  try {
    o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
      << escapeHtml(title) << "</title>\n<style>" << kStyle << "</style>\n<script>" << kScript
      << "</script></head>\n<body>\n<h1>" << escapeHtml(title)
      << "</h1>\n<table id=\"run-metadata\">";
    for (const ReportField& f : metadata)
      o << "<tr><th>" << escapeHtml(f.name) << "</th><td>" << escapeHtml(f.value) << "</td></tr>";
    o << "</table>\n<p>" << entries.size() << " entries: " << counts[3] << " errors, " << counts[2]
      << " failures, " << counts[1] << " warnings, " << counts[0]
      << " passes; worst first. Renders are shown through the OCIO display's default view, heat "
         "maps as computed: linear ones from 0 (black) to the value at the right of their legend "
         "(red), log ones over the 6 decades from 1e-6 (black, as is no difference) to 1 (red). "
         "Click an image to flip to the next of its view; the mouse wheel over it zooms (whole "
         "factors, pixelated).</p>\n<p id=\"image-check\">images not checked yet</p>\n"
         "<div id=\"controls\"><label><input type=\"checkbox\" id=\"failures-only\"> failures "
         "only</label> <label>zoom <select id=\"zoom\"><option value=\"0\">fit</option>";
    for (int z : {1, 2, 4, 8, 16, 32}) o << "<option value=\"" << z << "\">" << z << "x</option>";
    o << "</select></label> <span id=\"shown\"></span></div>\n";
    for (std::size_t ei = 0; ei < entries.size(); ++ei) {
      const ReportEntry& e = entries[ei];
      const char* status = reportStatusName(e.status);
      o << "<section class=\"" << status << "\"><h2>" << escapeHtml(e.title)
        << "<span class=\"status\">" << status << "</span></h2>\n";
      if (!e.message.empty()) o << "<pre>" << escapeHtml(e.message) << "</pre>\n";
      // The views: images grouped by flip key in the order of their first image.
      std::vector<std::vector<std::size_t>> views;
      for (std::size_t i = 0; i < e.images.size(); ++i) {
        auto same = std::find_if(views.begin(), views.end(), [&](const auto& v) {
          return !e.images[i].flip.empty() && e.images[v.front()].flip == e.images[i].flip;
        });
        if (same == views.end())
          views.push_back({i});
        else
          same->push_back(i);
      }
      for (const std::vector<std::size_t>& view : views) {
        std::vector<ImageLinks> links;
        for (std::size_t i : view) {
          std::string stem = "e";
          stem += std::to_string(ei) + '-' + std::to_string(i);
          links.push_back(writeImageFiles(e.images[i], stem, stage, filesName, folder));
        }
        const ReportImage& first = e.images[view.front()];
        o << "<figure class=\"view\" data-zoom=\"0\"><div class=\"frame\"><img src=\""
          << links.front().png << "\" alt=\"" << escapeHtml(first.label) << "\" width=\""
          << first.image.width() << "\" height=\"" << first.image.height()
          << "\" data-index=\"0\"></div>\n<figcaption><span class=\"label\">"
          << escapeHtml(first.label) << "</span><span class=\"pixel\"></span>"
          << (view.size() > 1 ? " (click to flip)" : "") << "<details><summary>full size</summary>";
        for (std::size_t k = 0; k < view.size(); ++k) {
          const ReportImage& image = e.images[view[k]];
          o << "<div class=\"variant" << (k ? "" : " current") << "\" data-src=\"" << links[k].png
            << "\" data-label=\"" << escapeHtml(image.label) << "\">"
            << (view.size() > 1 ? escapeHtml(image.label) + ": " : "") << "<a href=\""
            << links[k].png << "\">PNG</a>";
          if (!links[k].original.empty()) {
            const std::string ext = fs::path(links[k].original).extension().string();
            o << " <a href=\"" << links[k].original << "\">"
              << escapeHtml(ext.empty() ? "original" : ext.substr(1)) << "</a>";
          }
          o << "</div>";
        }
        o << "</details></figcaption></figure>\n";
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
  } catch (...) {
    fs::remove_all(stage, ec);  // no half-written files folder
    throw;
  }

  fs::remove_all(files, ec);
  if (ec) throw RenderError("report: cannot replace " + files.string() + ": " + ec.message());
  fs::rename(stage, files, ec);
  if (ec) throw RenderError("report: cannot rename " + stage.string() + ": " + ec.message());
  const std::string html = o.str();
  writeFileAtomically(path, std::vector<unsigned char>(html.begin(), html.end()));
}

}  // namespace crossray
