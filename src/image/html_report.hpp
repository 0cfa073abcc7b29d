#pragma once
// One self-contained HTML page comparing renders: per entry (a scene, a scene's pipeline)
// its images as PNG thumbnails embedded as data URIs, its metrics and its verdict, the worst
// entries first. `crossray check --report` and `crossray report` (the regression run) write
// it; nothing in the page refers to another file, so it can be mailed or archived alone.
//
// The page checks its own images when it loads: the <body> gets data-images-total,
// data-images-loaded and data-images-failed, and a line under the title says how many
// loaded (tests/regression/test_report_page.py reads them from headless Chromium).
#include <string>
#include <vector>

#include "image/image.hpp"

namespace crossray {

struct ReportImage {
  std::string label;
  std::vector<unsigned char> png;
  int width = 0, height = 0;
};

// The beauty layer of a render through the OCIO display's default view (the transform the
// display PNGs get), box-filtered down to at most maxWidth pixels wide.
ReportImage renderThumbnail(const Image& image, const std::string& label, int maxWidth = 320);
// The same for an image whose values are display values already (a heat map): the Raw view.
ReportImage displayValuesThumbnail(const Image& image, const std::string& label,
                                   int maxWidth = 320);

struct ReportMetric {
  std::string name;
  std::string value;
  bool bad = false;  // shown highlighted: the value that made the entry fail
};

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

enum class ReportStatus { Pass, Warning, Failure, Error };
const char* reportStatusName(ReportStatus status);  // "pass", "warning", "failure", "error"

struct ReportEntry {
  std::string title;
  ReportStatus status = ReportStatus::Pass;
  // Orders entries of one status, larger first: how far the worst metric is from (or over)
  // its limit, as the writer of the entry defines it.
  double severity = 0.0;
  std::string message;  // e.g. an error's text
  std::vector<ReportMetric> metrics;
  std::vector<ReportTable> tables;
  std::vector<ReportImage> images;
};

// The page's HTML: errors first, then failures, warnings and passes, each group by
// decreasing severity, then by title.
std::string htmlReport(const std::string& title, std::vector<ReportEntry> entries);

// Writes htmlReport(...) atomically (image_io.hpp's writeFileAtomically). Throws InputError
// for a path whose folder does not exist, RenderError if writing fails.
void writeHtmlReport(const std::string& path, const std::string& title,
                     std::vector<ReportEntry> entries);

}  // namespace crossray
