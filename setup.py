"""Build configuration beyond pyproject.toml: footfall's optional C speedups.

optional=True: without a C compiler the install still succeeds and footfall uses its
pure-numpy path (identical results, slower on large files)."""

from setuptools import Extension, setup

setup(ext_modules=[Extension("footfall._speedups", ["src/footfall/_speedups.c"], optional=True,
                             extra_compile_args=["-O2", "-ffp-contract=off"])])
