"""``compare``: two images' difference figures, a verdict in the exit status, a diff heat map.

Exit status (:class:`~shaderlab.cli._common.ExitStatus`): 0 within tolerance, 1 not, and 1 too when
the images cannot be compared (a file missing or unreadable, different sizes): the message on stderr
tells the two apart. ``render --compare`` shares the flags and the printing through :func:`add_tolerance_flags`
and :func:`report_comparison`.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from shaderlab.cli._common import ExitStatus, add_common_flags, levels
from shaderlab.errors import ShaderlabError

if TYPE_CHECKING:
    import numpy as np

    from shaderlab.compare import Tolerance

__all__ = ["add_tolerance_flags", "register", "report_comparison", "tolerance"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    parser = sub.add_parser(
        "compare", help="compare two images: difference figures, a heat map, exit 0 when within tolerance",
        description="Compare two images. Exit status 0 within tolerance; 1 not, or the images cannot be compared "
                    "(a file missing or unreadable, different sizes); 2 a wrong command line.",
    )
    parser.add_argument("first", type=Path, metavar="A.png", help="an image (e.g. a fresh render)")
    parser.add_argument("second", type=Path, metavar="B.png", help="the image to compare it with (e.g. a reference)")
    add_tolerance_flags(parser)
    add_common_flags(parser, top=False)
    parser.set_defaults(run=cmd_compare)


# shaderlab.compare.DEFAULT_MAX_DIFF, written out so `--help` need not import numpy (a test checks).
_DEFAULT_MAX_DIFF_TEXT = "1"


def add_tolerance_flags(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    parser.add_argument("--max-diff", type=levels, metavar="N",
                        help=f"largest allowed difference of any channel, 0-255 levels (default: "
                             f"{_DEFAULT_MAX_DIFF_TEXT}, unless only --min-psnr is given)")
    parser.add_argument("--min-psnr", type=_decibels, metavar="DB",
                        help="smallest allowed PSNR in dB (default: not checked)")
    parser.add_argument("--diff", type=Path, metavar="PNG", help="write a diff heat map here")


def tolerance(args: argparse.Namespace) -> Tolerance:
    """The tolerance ``--max-diff`` and ``--min-psnr`` give."""
    from shaderlab.compare import Tolerance

    return Tolerance(max_diff=args.max_diff, min_psnr=args.min_psnr)


def cmd_compare(args: argparse.Namespace) -> int:
    from shaderlab.compare import load_rgb

    first = load_rgb(args.first)
    second = load_rgb(args.second)
    return report_comparison(first, second, args, names=(str(args.first), str(args.second)))


def report_comparison(actual: np.ndarray, expected: np.ndarray, args: argparse.Namespace, *,
                      names: tuple[str, str]) -> int:
    """Print the figures of ``actual`` against ``expected``, write ``--diff``; return the exit status.
    Images that cannot be compared (different sizes) raise :class:`ShaderlabError`."""
    from shaderlab.compare import compare_images, diff_heatmap, format_psnr

    if args.diff is not None and args.diff.suffix.lower() != ".png":
        raise ShaderlabError(f"--diff {args.diff}: the heat map is a PNG; give a file name ending in .png")
    result = compare_images(actual, expected, tolerance(args), names=names)
    tol = result.tolerance
    width, height = result.size
    over = round(result.over_share * width * height)
    print(f"{names[0]} vs {names[1]} ({width}x{height})")
    print(f"  max difference:  {result.max_diff} levels")
    print(f"  mean difference: {result.mean_diff:.4f} levels")
    print(f"  PSNR:            {format_psnr(result.psnr)}")
    print(f"  over {tol.threshold} level{'s' if tol.threshold != 1 else ''}:    "
          f"{result.over_share * 100:.3f}% of pixels ({over} of {width * height})")
    if args.diff is not None:
        from shaderlab.render import save_png

        save_png(diff_heatmap(actual, expected), args.diff)  # its own message: a file in the way, a full disk
        print(f"  diff:            {args.diff}")
    print(f"  result:          {'ok' if result.passed else 'FAIL'} (allowed: {tol.describe()})")
    return ExitStatus.OK if result.passed else ExitStatus.FAILED


def _decibels(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of dB, like 40, got {text!r}") from None
    if value != value or value < 0:
        raise argparse.ArgumentTypeError(f"must be a PSNR of 0 dB or more, got {text!r}")
    return value
