"""Finds the shipped YAML files the way the C++ programs do (docs/ARCHITECTURE.md, "Search path"), reduced to
what the viewer needs: an explicit path as given, else KIND/NAME.yaml under $CHEETAH_CONFIG_DIR or the source
tree's config/."""
import os

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))  # apps/viewer/cheetahviewer/


def find(kind, name):
    if "/" in name or name.endswith(".yaml"):
        if not os.path.isfile(name):
            raise FileNotFoundError(f"no file {name}")
        return name
    for base in (os.environ.get("CHEETAH_CONFIG_DIR"), os.path.join(ROOT, "config")):
        if base:
            path = os.path.join(base, kind, name + ".yaml")
            if os.path.isfile(path):
                return path
    raise FileNotFoundError(f"no {kind} file '{name}' (looked for {kind}/{name}.yaml)")


def load(kind, name):
    path = find(kind, name)
    with open(path) as f:
        return path, yaml.safe_load(f) or {}
