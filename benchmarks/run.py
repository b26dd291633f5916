"""``make bench``: every benchmark of pinsmc, each printing ratios measured side by side in one run."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_controllers  # noqa: E402
import bench_step  # noqa: E402
import bench_sweep  # noqa: E402
import margins_time  # noqa: E402


def main() -> None:
    """Run the benchmarks in turn."""
    bench_step.main()
    print()
    bench_controllers.main()
    print()
    bench_sweep.main()
    print()
    margins_time.main()


if __name__ == "__main__":
    main()
