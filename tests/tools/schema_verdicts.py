#!/usr/bin/env python3
"""Judges campaign files against campaigns/schema.json (JSON Schema 2020-12, Debian's python3-jsonschema).

usage: schema_verdicts.py SCHEMA FILE...
Prints one JSON object: for each FILE, the list of the schema's errors ("PATH: message"), empty when valid.
A file that is not JSON gets the parser's error.
"""
import json
import sys

import jsonschema


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    verdicts = {}
    for path in sys.argv[2:]:
        try:
            with open(path, encoding="utf-8") as f:
                document = json.load(f)
        except ValueError as e:
            verdicts[path] = ["not JSON: %s" % e]
            continue
        verdicts[path] = sorted(
            "/" + "/".join(str(p) for p in error.absolute_path) + ": " + error.message
            for error in validator.iter_errors(document))
    json.dump(verdicts, sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
