"""Records where the library was built when the package is installed from a source tree: cheetahrpc/_build_info.py
names <repository>/build/lib (or $CHEETAHRPC_BUILD_DIR/lib), so an installed package finds the library of
the tree it came from.  Everything else is in pyproject.toml."""
import os

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_ROOT = os.path.dirname(HERE)


class BuildPyWithBuildInfo(build_py):
    def run(self):
        super().run()
        build_dir = os.path.abspath(os.environ.get("CHEETAHRPC_BUILD_DIR") or os.path.join(SOURCE_ROOT, "build"))
        target = os.path.join(self.build_lib, "cheetahrpc", "_build_info.py")
        os.makedirs(os.path.dirname(target), exist_ok=True)
        with open(target, "w") as f:
            f.write("# Written by setup.py at install time.\n")
            f.write(f"SOURCE_ROOT = {SOURCE_ROOT!r}\n")
            f.write(f"BUILD_LIB_DIR = {os.path.join(build_dir, 'lib')!r}\n")


setup(cmdclass={"build_py": BuildPyWithBuildInfo})
