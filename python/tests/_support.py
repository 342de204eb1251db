"""What the tests share: the run folders the test suite names in the environment."""
import os
import unittest


def env_dir(name):
    """The folder in environment variable `name`; the test is skipped (and
    the ctest fails on the skip) without it."""
    d = os.environ.get(name)
    if not d:
        raise unittest.SkipTest(f"{name} is not set")
    return d
