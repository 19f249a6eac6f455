"""Make the README's pictures of the Panda kitchen plan: GIF frames, the storyboard and the HTML viewer.

    python examples/readme_pictures.py [--seed 3] [--out docs]

Writes ``kitchen-gif-frames.png`` (three frames of the GIF ``--render plan.gif``
writes), ``kitchen-storyboard.png`` (``--render plan.png``) and
``kitchen-viewer.png`` (``--render plan.html`` in headless Chromium, half way
through the plan; needs Debian's ``chromium``).
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import tempfile
from pathlib import Path

from PIL import Image

import tamp

KITCHEN = Path(__file__).resolve().parents[1] / "domains" / "panda_kitchen"


def gif_frames(gif: Path, out: Path, picks: tuple[float, ...] = (0.0, 0.45, 1.0)) -> None:
    """Three frames of ``gif`` side by side, at half size."""
    with Image.open(gif) as im:
        frames = []
        for share in picks:
            im.seek(round(share * (im.n_frames - 1)))
            frames.append(im.convert("RGB").resize((im.width // 2, im.height // 2)))
    sheet = Image.new("RGB", (sum(f.width for f in frames), frames[0].height), "white")
    for k, frame in enumerate(frames):
        sheet.paste(frame, (k * frame.width, 0))
    sheet.save(out)


def viewer_shot(page: Path, out: Path, frame: int) -> bool:
    """A screenshot of the viewer at ``frame``; False when there is no chromium."""
    browser = shutil.which("chromium")
    if browser is None:
        return False
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                        "--enable-unsafe-swiftshader", "--disable-background-networking", "--no-first-run",
                        f"--user-data-dir={profile}", "--window-size=800,600", "--virtual-time-budget=30000",
                        f"--screenshot={out}", page.resolve().as_uri() + f"#frame={frame}"],
                       capture_output=True, timeout=180, check=False)
    return out.exists()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--out", type=Path, default=Path("docs"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    problem = tamp.load(KITCHEN, seed=args.seed)
    solution = tamp.solve(problem, max_time=120, seed=args.seed)
    if not solution.solved:
        raise SystemExit(f"kitchen seed {args.seed}: {solution.status.value}: {solution.message}")
    with tempfile.TemporaryDirectory() as work:
        gif = Path(tamp.render_plan(problem, solution, str(Path(work) / "plan.gif")))
        gif_frames(gif, args.out / "kitchen-gif-frames.png")
        tamp.render_plan(problem, solution, str(args.out / "kitchen-storyboard.png"))
        page = Path(tamp.render_plan(problem, solution, str(Path(work) / "plan.html")))
        import base64
        import gzip
        import json
        import re

        packed = re.search(r'id="tamp-plan" type="application/octet-stream">([^<]*)<', page.read_text()).group(1)
        frames = len(json.loads(gzip.decompress(base64.b64decode(packed)))["frames"])
        shot = viewer_shot(page, args.out / "kitchen-viewer.png", frames * 2 // 3)
    print("wrote", ", ".join(str(args.out / n) for n in ("kitchen-gif-frames.png", "kitchen-storyboard.png")
                             + (("kitchen-viewer.png",) if shot else ())))


if __name__ == "__main__":
    main()
