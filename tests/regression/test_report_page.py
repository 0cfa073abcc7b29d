#!/usr/bin/env python3
"""The HTML report works in a browser: headless Chromium opens the pages `crossray check
--report` and `crossray report` write, after their folder has been moved.

  test_report_page.py CROSSRAY SCRATCH_DIR

The page records on <body> how many of its images loaded (image/html_report.hpp); Chromium's
--dump-dom prints the DOM after the load event (--virtual-time-budget lets the images a click
asks for load first), so the test reads the counts from it. For the interactions the test
copies a page beside itself with a script added that clicks, scrolls and filters, and records
what it saw on <body> the same way.
1. check --report on two scenes (one file named with <, &, quotes): 12 views (per scene
   stage 1's trace/raster, heat map and log heat map, stage 2's per-level heat maps, linear
   and log, and its finest trace/raster), all loaded; the run's metadata (commit as
   `crossray --version` prints it, a date within the hour, the command line, CPU, threads,
   Embree ISA); the odd name rendered as text.
2. crossray report on entries a regression test would leave (a failure, an error, a pass, a
   warning): 4 views, all loaded; metadata recorded in the renders.
3. Both pages, their folder moved: every href and src is relative, stays in the folder and
   names an existing file; nothing external (no scheme, no <link>, no script src).
4. Interactions: a click flips the view's src to its next image (which loads) and back;
   "failures only" hides exactly the pass and warning entries; the wheel zooms by whole
   factors with pixelated scaling.
5. The control: a page with one image file corrupted reports 1 failed image.
6. A bad entry is refused with exit 2 naming the file, and no page is written.
"""
import datetime
import json
import os
import re
import shutil
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "tools"))
import refs_settings  # noqa: E402

crossray, scratch = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


chromium = shutil.which("chromium")
if not chromium:
    print("chromium not installed (tools/install-deps installs Debian's chromium)")
    sys.exit(1 if os.environ.get("CI") == "true" else 77)

# The script a test copy of a page gets: it runs after the page's own load handler, then
# records on <body> what the clicks, the wheel and the filter did.
PROBE = r"""<script>window.addEventListener('load',function(){
var b=document.body,r={},views=[].slice.call(document.querySelectorAll('figure.view'));
var fig=views.find(function(f){return f.querySelectorAll('.variant').length>1;});
var img=fig.querySelector('img'),v=fig.querySelectorAll('.variant');
r.before=img.getAttribute('src');r.expected=v[1].dataset.src;
img.addEventListener('load',function(){r.flippedWidth=img.naturalWidth;
for(var i=1;i<v.length;i++)img.click();r.back=img.getAttribute('src');
var visible=function(){return [].filter.call(document.querySelectorAll('section'),function(s){
return getComputedStyle(s).display!='none';}).map(function(s){return s.className;});};
r.shownBefore=visible();var only=document.getElementById('failures-only');only.click();
r.shownAfter=visible();only.click();r.shownAgain=visible().length;
var z=views.find(function(f){return f.querySelectorAll('.variant').length==1;});
var zi=z.querySelector('img'),frame=z.querySelector('.frame');
var wheel=function(d){frame.dispatchEvent(new WheelEvent('wheel',{deltaY:d,bubbles:true,cancelable:true}));};
wheel(-1);wheel(-1);r.zoom=z.dataset.zoom;r.zoomWidth=zi.getBoundingClientRect().width;
r.naturalWidth=zi.naturalWidth;r.rendering=getComputedStyle(zi).imageRendering;
wheel(1);wheel(1);r.zoomBack=z.dataset.zoom;
r.titles=[].map.call(document.querySelectorAll('h2'),function(h){return h.firstChild.textContent;});
b.dataset.probe=JSON.stringify(r);},{once:true});
img.click();r.after=img.getAttribute('src');r.label=fig.querySelector('.label').textContent;
r.labelExpected=v[1].dataset.label;});</script>"""


def dump(page):
    """The DOM of `page` after its load event (and 2 s of virtual time), or None."""
    r = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                        "--disable-background-networking", "--no-first-run", "--disable-extensions",
                        f"--user-data-dir={os.path.join(scratch, 'chromium-profile')}",
                        "--virtual-time-budget=2000", "--dump-dom", "file://" + page],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0 or "<body" not in r.stdout:
        print(f"chromium exited with {r.returncode}\n{r.stderr[-2000:]}")
        return None
    return r.stdout


def image_counts(dom):
    """(total, loaded, failed) as the page recorded them in headless Chromium."""
    body = re.search(r"<body([^>]*)>", dom or "")
    if not body:
        return None
    counts = {k: int(v) for k, v in re.findall(r'data-images-(total|loaded|failed)="(\d+)"', body.group(1))}
    return (counts["total"], counts["loaded"], counts["failed"]) if len(counts) == 3 else None


def probe(page):
    """Runs PROBE on a copy of `page` beside it; the dict it recorded (and the DOM)."""
    html = open(page, encoding="utf-8").read()
    copy = page[:-5] + "-probe.html"
    with open(copy, "w", encoding="utf-8") as f:
        f.write(html.replace("</body>", PROBE + "</body>"))
    dom = dump(copy)
    os.remove(copy)
    found = re.search(r'data-probe="([^"]*)"', dom or "")
    if not found:
        print("the probe recorded nothing")
        return {}, dom
    import html as html_module
    return json.loads(html_module.unescape(found.group(1))), dom


def links_resolve(page, expected_files):
    """Every href and src is relative, inside the page's folder, and names an existing file."""
    html = open(page, encoding="utf-8").read()
    folder = os.path.dirname(page)
    targets = re.findall(r'(?:href|src|data-src)="([^"]*)"', html)
    check(len(targets) >= expected_files, f"{page}: {len(targets)} links, expected at least {expected_files}")
    from urllib.parse import unquote
    for t in targets:
        path = os.path.normpath(os.path.join(folder, unquote(t)))
        check(not re.match(r"^[a-z]+:|^/", t) and path.startswith(folder + os.sep) and os.path.isfile(path),
              f"{page}: the link {t!r} does not name a file in the page's folder")
    check(not re.search(r"<link|<script[^>]*src|https?:", html), f"{page}: refers to something outside")


def metadata(html):
    return dict(re.findall(r"<tr><th>([^<]*)</th><td>([^<]*)</td></tr>", html.split("</table>")[0]))


def run(*args):
    r = subprocess.run([crossray, *args], cwd=root, capture_output=True, text=True)
    print(f"$ crossray {' '.join(args)} -> exit {r.returncode}\n{r.stdout[-1500:]}{r.stderr[-1500:]}", end="")
    return r


def recent(date):
    """An ISO 8601 UTC date within the hour (the page was written seconds ago)."""
    try:
        when = datetime.datetime.strptime(date, "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=datetime.timezone.utc)
    except ValueError:
        return False
    return abs((datetime.datetime.now(datetime.timezone.utc) - when).total_seconds()) < 3600


run_dir = os.path.join(scratch, "run")
os.makedirs(run_dir)
odd_title = "odd <b>name & \"quoted\" 'too'"
odd_scene = os.path.join(run_dir, odd_title + ".yaml")
shutil.copy(os.path.join(root, "scenes", "three_spheres.yaml"), odd_scene)
version = subprocess.run([crossray, "--version"], capture_output=True, text=True).stdout
commit = re.search(r"\(([^)]*)\)", version).group(1)

# 1. check --report
# 120 x 90: spot_lights' balls cover the 64 pixels stage 2 needs to judge an object.
r = run("check", odd_scene, "scenes/spot_lights.yaml", "--width", "120", "--height", "90", "--threads", "2",
        "--report", os.path.join(run_dir, "check.html"))
check(r.returncode == 0, f"check exited with {r.returncode}")
check(os.path.exists(os.path.join(run_dir, "check.html")), "check --report wrote no page")

# 2. crossray report on regression entries: a failure (its render inside the folder, its
# reference outside), an error naming a missing image, a pass and a warning.
reference = os.path.join(root, "reference", "three_spheres-trace.exr")
entries = os.path.join(run_dir, "regression")


def entry(name, status, images=(), message=""):
    folder = os.path.join(entries, name)
    os.makedirs(folder)
    with open(os.path.join(folder, "report-entry.json"), "w", encoding="utf-8") as f:
        json.dump({"title": name.replace("/", " / "), "status": status, "severity": 2.5, "message": message,
                   "metrics": [{"name": "max abs error", "value": "0.5", "bad": status == "failure"}],
                   "images": list(images)}, f)
    return folder


failed = entry("three_spheres/trace", "failure")
render = os.path.join(failed, "render.exr")
shutil.copy(os.path.join(root, "reference", "three_spheres-raster.exr"), render)
run("diff", reference, render, "--quiet", "-o", os.path.join(failed, "diff.png"))
with open(os.path.join(failed, "report-entry.json"), encoding="utf-8") as f:
    failed_entry = json.load(f)
failed_entry["images"] = [{"label": "rendered", "path": "render.exr", "flip": "compare", "run": True},
                          {"label": "reference", "path": reference, "flip": "compare"},
                          {"label": "heat map", "path": "diff.png", "kind": "display"},
                          {"label": "log heat map", "kind": "log-heat", "paths": [reference, "render.exr"]}]
with open(os.path.join(failed, "report-entry.json"), "w", encoding="utf-8") as f:
    json.dump(failed_entry, f)
entry("missing/raster", "error", [{"label": "rendered", "path": "render.exr"}], "the render failed")
entry("passing/trace", "pass", [{"label": "rendered", "path": reference}])
entry("warned/raster", "warning")
r = run("report", entries, "-o", os.path.join(run_dir, "report.html"))
check(r.returncode == 0, f"report exited with {r.returncode}")
check(os.path.exists(os.path.join(run_dir, "report.html")), "crossray report wrote no page")

# 3. Move the folder: everything must still work from where it now is.
moved = os.path.join(scratch, "moved")
shutil.move(run_dir, moved)
check_page, report_page = os.path.join(moved, "check.html"), os.path.join(moved, "report.html")
if os.path.exists(check_page):
    html = open(check_page, encoding="utf-8").read()
    # Per scene 20 files: stage 1's trace and raster (PNG + EXR) and 2 heat maps, stage 2's 5
    # levels' 2 heat maps, its finest trace and raster (PNG + EXR); each linked at least once.
    links_resolve(check_page, 40)
    check(len(os.listdir(os.path.join(moved, "check-files"))) == 40, "check page: expected 40 image files")
    check(image_counts(dump(check_page)) == (12, 12, 0), "check page: expected 12 views, all loaded")
    check(html.count('<section class="pass">') == 2, "check page: expected two passing sections")
    check("mean abs / image mean" in html and "log scale 1e-6 to 1, stage 2 level 64" in html,
          "check page: no stage 1 metrics or no stage 2 log heat maps")
    m = metadata(html)
    print("check page metadata:", m)
    check(m.get("commit") == commit, f"check page: commit {m.get('commit')!r}, expected {commit!r}")
    check(recent(m.get("date", "")), f"check page: date {m.get('date')!r} is not ISO 8601 UTC within the hour")
    check("crossray check " in m.get("command line", "") and "--threads 2" in m.get("command line", ""),
          "check page: no command line")
    check(m.get("threads used") == "2" and m.get("CPU", "unknown") != "unknown" and
          int(m.get("hardware threads", "0")) >= 1, "check page: no machine")
    check(m.get("Embree ISA") in ("sse2", "sse4.2", "avx", "avx2", "avx512"), "check page: no Embree ISA")
    # Escaped: the odd file name is text in the page (as Chromium reads it), never markup.
    escaped = "odd &lt;b&gt;name &amp; &quot;quoted&quot; &#39;too&#39;"
    check(escaped in html and "<b>name" not in html, "check page: the odd scene name is not escaped")
    result, _ = probe(check_page)
    check(any(t.endswith("/" + odd_title + ".yaml") for t in result.get("titles", [])),
          f"check page: the odd name does not read back as text: {result.get('titles')}")
    check(result.get("after") != result.get("before") and result.get("after") == result.get("expected"),
          f"check page: a click did not flip: {result}")

    # 5. the control: one image file corrupted.
    first = re.search(r'<img src="([^"]*)"', html).group(1)
    with open(os.path.join(moved, first), "wb") as f:
        f.write(b"\x89PNG not really")
    check(image_counts(dump(check_page)) == (12, 11, 1), "control: a corrupted image is not counted as failed")

if os.path.exists(report_page):
    html = open(report_page, encoding="utf-8").read()
    links_resolve(report_page, 6)
    check("regression/three_spheres/trace/render.exr" in html, "report page: the render is not linked in place")
    check(image_counts(dump(report_page)) == (4, 4, 0), "report page: expected 4 views, all loaded")
    order = [html.find(t) for t in ("missing / raster", "three_spheres / trace", "warned / raster", "passing / trace")]
    check(order == sorted(order) and -1 not in order, f"report page: not worst first: {order}")
    check("rendered: " in html and "render.exr" in html, "report page: the missing image is not named")
    m = metadata(html)
    print("report page metadata:", m)
    recorded = refs_settings.render_metadata(os.path.join(moved, "regression", "three_spheres", "trace", "render.exr"))
    check(m.get("commit") == recorded.get("gitCommit") + " (recorded in the renders)",
          f"report page: commit {m.get('commit')!r}, the render records {recorded.get('gitCommit')!r}")
    check("crossray report " in m.get("command line", "") and recent(m.get("date", "")), "report page: no command line or date")
    check(m.get("libm (recorded in the renders)") == recorded.get("libm"), "report page: libm not from the render")
    check(recorded.get("commandLine") in html, "report page: the render's command line is not shown")

    # 4. interactions
    result, _ = probe(report_page)
    print("report page probe:", result)
    check(result.get("after") != result.get("before") and result.get("after") == result.get("expected")
          and result.get("label") == result.get("labelExpected") and result.get("back") == result.get("before"),
          f"report page: a click did not flip to the next image and back: {result}")
    # The flipped-to image (the reference's 160 x 120 display PNG) loaded.
    check(result.get("flippedWidth") == 160, "report page: the flipped-to image did not load")
    check(result.get("shownBefore") == ["error", "failure", "warning", "pass"]
          and result.get("shownAfter") == ["error", "failure"] and result.get("shownAgain") == 4,
          f"report page: failures only did not hide exactly the passing and warning entries: {result}")
    # Two wheel steps up from "fit": 2x, exactly twice the image's pixels wide.
    check(result.get("zoom") == "2" and result.get("zoomWidth") == 2 * result.get("naturalWidth", 0)
          and result.get("rendering") == "pixelated" and result.get("zoomBack") == "0",
          f"report page: the wheel did not zoom by whole factors, pixelated: {result}")

# 6. A bad entry is refused with exit 2 naming the file, and no page is written.
bad_dir = os.path.join(scratch, "bad")
os.makedirs(bad_dir)
bad_entry = os.path.join(bad_dir, "report-entry.json")
with open(bad_entry, "w", encoding="utf-8") as f:
    f.write('{"title": "x", "status": "splendid"}')
bad_page = os.path.join(scratch, "bad.html")
r = run("report", bad_dir, "-o", bad_page)
check(r.returncode == 2 and bad_entry in r.stderr and "splendid" in r.stderr,
      f"a bad entry gave exit {r.returncode} without naming the file and the value")
check(not os.path.exists(bad_page) and not os.path.exists(os.path.join(scratch, "bad-files")),
      "a refused report still wrote a page")

print("PASS" if not failures else f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
