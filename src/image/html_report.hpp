#pragma once
// The HTML page comparing renders: the run's metadata (commit, date, command line, machine),
// then per entry (a scene, a scene's pipeline) its images, its metrics and its verdict, the
// worst entries first. `crossray check --report` and `crossray report` (the regression run)
// write it (docs/references.md, "The report").
//
// PAGE.html comes with a folder PAGE-files/ beside it holding every image at full size: a
// display PNG per image (what the page shows) and, for renders, the linear EXR. Every link in
// the page is relative and stays inside the page's folder (a file named from outside it is
// copied into PAGE-files/), so the folder can be moved, archived or served as it is. The page
// needs nothing else: CSS and script are inline.
//
// In the page: images with the same flip key show as one view that a click flips to the next
// (trace and raster, reference and render); the mouse wheel over an image, or the zoom
// menu, enlarges it by whole factors with pixelated scaling (pixel-exact) and names the pixel
// under the pointer; "failures only" hides the passing and warning entries. When it loads the
// page checks its own images: <body> gets data-images-total, data-images-loaded and
// data-images-failed, and a line under the title says how many loaded
// (tests/regression/test_report_page.py reads them from headless Chromium).
#include <string>
#include <vector>

#include "image/image.hpp"

namespace crossray {

struct ReportImage {
  std::string label;
  Image image;
  // Display values already (a heat map): shown through the Raw view and given no EXR.
  // Otherwise a linear render, shown through the OCIO display's default view.
  bool displayValues = false;
  // The file the image was read from, linked as the original; empty: the page writes it
  // (an EXR for a render).
  std::string sourceFile;
  // Images of an entry with the same non-empty key share one view, in order, a click
  // showing the next.
  std::string flip;
};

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

// One row of the run's metadata table (the <table id="run-metadata">).
struct ReportField {
  std::string name;
  std::string value;
};

// The metadata every page starts with: commit, date (now, UTC, ISO 8601), command line, the
// CPU model (/proc/cpuinfo's first "model name", "unknown" without one) and its hardware
// threads. Callers add what they know of the run (Embree's ISA, libm, threads used).
std::vector<ReportField> reportRunMetadata(const std::string& commit,
                                           const std::string& commandLine);

// The folder of images beside a page: "DIR/NAME.html" -> "DIR/NAME-files".
std::string reportFilesFolder(const std::string& pagePath);

// Writes the page and its files folder. The folder is written first under a temporary name
// and replaces an earlier one, the page last and atomically (image_io.hpp's
// writeFileAtomically), so a failure leaves no half-written report. Entries are ordered
// errors first, then failures, warnings and passes, each group by decreasing severity, then
// by title. Throws InputError for a path whose folder does not exist or that is a folder,
// RenderError if writing fails.
void writeHtmlReport(const std::string& path, const std::string& title,
                     const std::vector<ReportField>& metadata, std::vector<ReportEntry> entries);

}  // namespace crossray
