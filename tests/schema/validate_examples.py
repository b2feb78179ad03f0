#!/usr/bin/env python3
"""Checks the committed JSON Schemas with a real validator (python3-jsonschema):
every example scene and capture script in configs/ must pass, and so must the valid
test scenes; every bad-input fixture that the loader rejects for its shape (unknown
key, wrong type, out-of-range number) must fail. The loader's side of the last claim
is tests/unit/schema_test.cpp (ShapeFixtures*), which parses the same files."""
import glob
import json
import os
import sys

import jsonschema

source = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
data = os.path.join(source, "tests", "data", "scenes")


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def validator(name):
    schema = load(os.path.join(source, "configs", "schema", name))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


scene = validator("scene.schema.json")
capture = validator("capture.schema.json")
failures = []


def expect_valid(v, files):
    if not files:
        failures.append("no files matched")
    for f in files:
        errors = list(v.iter_errors(load(f)))
        for e in errors:
            failures.append(f"{f}: rejected at /{'/'.join(map(str, e.absolute_path))}: {e.message}")


def expect_invalid(v, files):
    if not files:
        failures.append("no files matched")
    for f in files:
        if v.is_valid(load(f)):
            failures.append(f"{f}: accepted, but the loader rejects it for its shape")


examples = sorted(glob.glob(os.path.join(source, "configs", "*.json")) +
                  glob.glob(os.path.join(source, "configs", "public", "*.json")))
scripts = sorted(glob.glob(os.path.join(source, "configs", "captures", "*.json")))
expect_valid(scene, examples)
expect_valid(capture, scripts)
expect_valid(scene, [os.path.join(data, n) for n in ("full.json", "minimal.json")])
expect_valid(capture, [os.path.join(data, "capture", "basic.json")])

expect_invalid(scene, [os.path.join(data, n) for n in ("many_errors.json", "unknown_key.json")] +
               sorted(glob.glob(os.path.join(data, "shape", "*.json"))))
expect_invalid(capture, [os.path.join(data, "capture", "errors.json")] +
               sorted(glob.glob(os.path.join(data, "capture_shape", "*.json"))))

for f in failures:
    print(f)
checked = len(examples) + len(scripts)
print(f"{checked} example files checked, {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
