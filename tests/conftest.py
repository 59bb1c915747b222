import functools

import pytest

import vmgrasp


@functools.cache
def cached_plan(kind: str, size: float):
    template = {
        "cylinder": lambda: vmgrasp.Cylinder(diameter=size),
        "sphere": lambda: vmgrasp.Sphere(diameter=size),
        "box": lambda: vmgrasp.FlatBox(thickness=size),
    }[kind]()
    return vmgrasp.plan(template)


@pytest.fixture(scope="session")
def plan_of():
    return cached_plan
