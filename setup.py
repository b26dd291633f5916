"""The optional compiled plant step (``pinsmc.simulation._plant_step``); everything else is in pyproject.toml.

The extension links the C++ Pinocchio library of the ``pin`` wheel (headers and ``libpinocchio_default`` in its
``cmeel.prefix``), Eigen's headers from ``cmeel-eigen``, nanobind, and numpy's C API for the arrays of its per-sample
call, all build requirements. Where it cannot be
built (no C++ compiler, no Python headers) the install goes on without it and says so: pinsmc then runs on the
Python path (docs/simulation.md). ``PINSMC_BUILD_COMPILED=0`` skips the build; ``=1`` makes a failure an error.
"""

from __future__ import annotations

import os
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

MODULE = "pinsmc.simulation._plant_step"
SOURCE = "src/pinsmc/simulation/_plant_step.cpp"


def _cmeel_prefixes() -> list[Path]:
    """The ``cmeel.prefix`` folders on the build environment's path (pin's and cmeel-eigen's wheels install there)."""
    found = []
    for entry in sys.path:
        prefix = Path(entry) / "cmeel.prefix"
        if prefix.is_dir() and prefix not in found:
            found.append(prefix)
    return found


def _extension() -> Extension:
    import nanobind
    import numpy

    prefixes = _cmeel_prefixes()
    includes = [str(p / "include") for p in prefixes] + [str(p / "include" / "eigen3") for p in prefixes]
    nb = Path(nanobind.source_dir()).parent
    return Extension(
        MODULE,
        sources=[SOURCE],
        include_dirs=[str(nb / "include"), str(nb / "ext" / "robin_map" / "include"), numpy.get_include(), *includes],
        library_dirs=[str(p / "lib") for p in prefixes],
        libraries=["pinocchio_default", "boost_serialization"],
        define_macros=[("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", None), ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
                       ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"), ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
                       ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"), ("NDEBUG", None)],
        # -ffp-contract=off: no fused multiply-add, so every product and sum rounds as numpy's do.
        extra_compile_args=["-std=c++17", "-O2", "-g0", "-ffp-contract=off", "-fvisibility=hidden",
                            "-fno-strict-aliasing", "-w"],
        extra_link_args=["-Wl,--as-needed"],
        language="c++",
    )


class OptionalBuildExt(build_ext):
    """Build the extension when a C++ compiler and Python's headers are there; otherwise say so and go on."""

    def run(self) -> None:
        if os.environ.get("PINSMC_BUILD_COMPILED") == "0":
            self._skip("PINSMC_BUILD_COMPILED=0")
            return
        header = Path(sysconfig.get_paths()["include"]) / "Python.h"
        if not header.is_file():
            self._skip(f"Python's headers are missing ({header}; on Debian: apt-get install python3-dev)")
            return
        try:
            super().run()
        except Exception as error:  # noqa: BLE001 - any build failure leaves the Python path
            self._skip(f"the build failed: {error}")

    def build_extension(self, ext: Extension) -> None:
        """Compile nanobind's own sources first (as its CMake rules do: with NB_BUILD), then the module."""
        import nanobind

        source = Path(nanobind.source_dir()) / "nb_combined.cpp"
        ext.extra_objects = self.compiler.compile(
            [str(source)], output_dir=self.build_temp, macros=[("NB_BUILD", None), ("NB_COMPACT_ASSERTIONS", None)],
            include_dirs=ext.include_dirs + [sysconfig.get_paths()["include"]], extra_postargs=ext.extra_compile_args)
        super().build_extension(ext)

    def _skip(self, why: str) -> None:
        if os.environ.get("PINSMC_BUILD_COMPILED") == "1":
            raise RuntimeError(f"pinsmc: the compiled plant step was required (PINSMC_BUILD_COMPILED=1): {why}")
        print(f"pinsmc: the compiled plant step is not built ({why}); pinsmc runs on the Python path "
              "(the same numbers, slower)", file=sys.stderr)


setup(ext_modules=[_extension()], cmdclass={"build_ext": OptionalBuildExt})
