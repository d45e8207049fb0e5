# The Python package sht_tracker (python/sht_tracker), for catkin_python_setup(): catkin relays it
# into the devel space and installs it beside the generated sht_tracker.msg. Not for pip.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["sht_tracker"], package_dir={"": "python"}))
