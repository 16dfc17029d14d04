#!/usr/bin/python3
"""Open a delam study report in headless Chromium: it renders, its screenshot is not blank, and
every image loads.

    check_report.py REPORT_DIR SCREENSHOT.png

1. `chromium --headless --screenshot` of REPORT_DIR/index.html; the PNG must exist and not be
   one flat colour (matplotlib reads it; the pixel standard deviation must be > 0.01).
2. A copy of the page with a script that, after the load event, marks every <img> with
   data-loaded="yes" (complete and naturalWidth > 0) or "no", is dumped with `--dump-dom`; every
   image must be "yes" and there must be at least one. The copy lives beside index.html (so that
   the relative image paths resolve) and is removed afterwards.
Exit status 0 when every check passes; otherwise it prints what failed.
"""
import os
import re
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--hide-scrollbars",
         "--no-first-run", "--disable-extensions", "--allow-file-access-from-files"]


def chromium(args, home):
    env = dict(os.environ, HOME=home, XDG_CONFIG_HOME=home, XDG_CACHE_HOME=home)
    return subprocess.run([CHROMIUM] + FLAGS + [f"--user-data-dir={home}/profile"] + args,
                          capture_output=True, text=True, timeout=180, env=env)


def main():
    report, shot = sys.argv[1], sys.argv[2]
    index = os.path.abspath(os.path.join(report, "index.html"))
    home = os.path.abspath(shot) + ".chromium"
    os.makedirs(home, exist_ok=True)
    problems = []

    r = chromium([f"--screenshot={os.path.abspath(shot)}", "--window-size=1280,2400", "file://" + index], home)
    if not os.path.exists(shot):
        problems.append(f"no screenshot (chromium exit {r.returncode}: {r.stderr[-500:]})")
    else:
        px = mpimg.imread(shot)
        if px.std() <= 0.01:
            problems.append(f"screenshot {shot} is blank (pixel std {px.std():.4f})")
        else:
            print(f"screenshot {shot}: {px.shape[1]}x{px.shape[0]}, pixel std {px.std():.3f}")

    with open(index) as f:
        page = f.read()
    n_img = len(re.findall(r"<img\b", page))
    marker = ("<script>window.addEventListener('load',function(){for(const i of document.images)"
              "i.setAttribute('data-loaded',(i.complete&&i.naturalWidth>0)?'yes':'no');"
              "document.body.setAttribute('data-checked','done');});</script></body>")
    probe = os.path.join(os.path.dirname(index), "_image_check.html")
    with open(probe, "w") as f:
        f.write(page.replace("</body>", marker, 1))
    try:
        r = chromium(["--dump-dom", "--virtual-time-budget=10000", "file://" + probe], home)
    finally:
        os.remove(probe)
    dom = r.stdout
    if 'data-checked="done"' not in dom:
        problems.append(f"the page never finished loading (chromium exit {r.returncode}: {r.stderr[-500:]})")
    yes = len(re.findall(r'data-loaded="yes"', dom))
    no = re.findall(r'<img[^>]*data-loaded="no"[^>]*>', dom)
    if n_img == 0:
        problems.append("the report has no images")
    if no:
        problems.append(f"{len(no)} image(s) did not load: " + "; ".join(no[:5]))
    if yes != n_img:
        problems.append(f"{yes} of {n_img} images loaded")
    print(f"images: {yes} of {n_img} loaded")
    shutil.rmtree(home, ignore_errors=True)
    if problems:
        print("\n".join("FAIL: " + p for p in problems))
        sys.exit(1)
    print("report OK")


if __name__ == "__main__":
    main()
