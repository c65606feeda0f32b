# Python package of the hexa tools (src/hexa_bringup), installed by catkin_python_setup().
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["hexa_bringup"], package_dir={"": "src"}))
