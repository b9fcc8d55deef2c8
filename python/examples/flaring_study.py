"""A flaring study in a loop: the flaring scale beta of a config from 0 to 2, and at each step
the flaring W2/W1, the area A, the capture area A_in and the fraction that falls in, drawn with
matplotlib; with the energetics dE = c_g A_in - A of SI eq. 18 (beta_g = beta_c = 1).

    pip install ./python matplotlib
    python python/examples/flaring_study.py [CONFIG_OR_PRESET] [--steps N] [--delta D] [--out FILE]

Ctrl-C stops a capture under way (KeyboardInterrupt).
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import peristome  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default="example", help="a config file or a preset name")
    parser.add_argument("--to", type=float, default=2.0, help="the last flaring scale beta")
    parser.add_argument("--steps", type=int, default=9)
    parser.add_argument("--delta", type=float, default=0.05, help="seed spacing")
    parser.add_argument("--out", default="flaring-study.png")
    args = parser.parse_args()

    base = peristome.load(args.config)
    betas = np.linspace(0.0, args.to, args.steps)
    rows = []
    for beta in betas:
        surface = base.with_changes(flaring=float(beta))
        capture = surface.capture(delta=args.delta)
        summary = capture.summary
        rows.append(
            (
                surface.measures()["flaring"],
                summary["area"],
                summary["area_in"],
                summary["percent_in"] / 100.0,
            )
        )
        print(
            f"beta = {beta:.3f}  W2/W1 = {rows[-1][0]:.4f}  A = {summary['area']:.6f}  "
            f"A_in = {summary['area_in']:.6f}  in {summary['percent_in']:.2f} % of "
            f"{summary['seeds']} seeds"
        )
    flaring, area, area_in, fraction_in = map(np.array, zip(*rows))

    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(13, 4))
    left.plot(flaring, area, "o-", label="A (surface)")
    left.plot(flaring, area_in, "s-", label="A_in (capture area)")
    left.set_xlabel("flaring W2/W1")
    left.set_ylabel("area (units of the base curve squared)")
    left.legend()
    middle.plot(flaring, fraction_in, "o-")
    middle.set_xlabel("flaring W2/W1")
    middle.set_ylabel("fraction of seeds that fall in")
    for c_g in (1.0, 1.25, 1.5, 1.75, 2.0):
        right.plot(flaring, c_g * area_in - area, "o-", label=f"c_g = {c_g}")
    right.set_xlabel("flaring W2/W1")
    right.set_ylabel("dE = c_g A_in - A")
    right.legend(fontsize="small")
    fig.suptitle(f"flaring study of {base.file}: beta from 0 to {args.to} in {args.steps} steps")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
