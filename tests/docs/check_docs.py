#!/usr/bin/env python3
"""Checks that the user documentation shows only what exists (ctest label `docs`).

Usage: check_docs.py --fsidoe PATH --fsi-solve PATH [--root DIR] [FILE.md ...]
(default files: README.md and docs/*.md under the root).

1. Every command that starts with `fsidoe` or `fsi-solve` (any directory before the name, a `$ ` prompt
   and VAR=value assignments allowed) in a fenced shell block (sh, bash, shell, console), and every inline
   code span that starts so, names real subcommands, and each flag it uses is in that subcommand's --help.
   docs/architecture.md's inline spans are not checked: it describes internals too, such as the
   supervisor's hidden `__supervise` argument. In inline spans `[`, `]`, `...` and `\\|` (a table's escaped alternative) are synopsis notation; an
   upper-case placeholder where a subcommand goes (`fsidoe SUBCOMMAND --help`) stands for any.
2. Every fenced block opened with ```json campaign is a whole campaign file that `fsidoe design` accepts.
3. Every relative link or image points at a file or directory that exists.
4. Every key campaigns/schema.json defines (properties at any depth, the names `fixed` and a constraint's
   coefficients may use, the values of enums) appears in docs/campaign.md in backticks.
Prints one line per problem (FILE:LINE: what) and exits 1 when there is any.
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

SHELL_FENCES = {"sh", "bash", "shell", "console"}
FENCE = re.compile(r"^\s*(```+|~~~+)\s*(.*)$")
INLINE_CODE = re.compile(r"(`+)(.+?)\1")
LINK = re.compile(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
OPTION_LINE = re.compile(r"^  (-[\w,-]+)(?:\s+([A-Z]+)\b)?")
NUMBER = re.compile(r"^-?\d+(\.\d*)?([eE][-+]?\d+)?$")
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=")
INLINE_UNCHECKED = {"architecture.md"}
VALUE_TYPES = {"TEXT", "INT", "UINT", "FLOAT", "NUMBER"}


class Program:
    """A binary's subcommands and flags as its --help lists them (read once per subcommand)."""

    def __init__(self, path):
        self.path = path
        self.cache = {}

    def help(self, chain):
        """(subcommands, {flag: takes a value}) of `PROGRAM CHAIN... --help`."""
        key = tuple(chain)
        if key not in self.cache:
            run = subprocess.run([self.path, *chain, "--help"], capture_output=True, text=True, timeout=30)
            if run.returncode != 0:
                raise RuntimeError(f"`{self.path} {' '.join(chain)} --help` exited {run.returncode}")
            options, _, subcommand_text = run.stdout.partition("Subcommands:")
            subcommands = {m.group(1) for m in re.finditer(r"^  (\S+)\s", subcommand_text, re.M)}
            flags = {}
            for line in options.partition("Options:")[2].splitlines():
                match = OPTION_LINE.match(line)
                if match:
                    for name in match.group(1).split(","):
                        flags[name] = match.group(2) in VALUE_TYPES
            self.cache[key] = (subcommands, flags)
        return self.cache[key]


def without_assignments(words):
    """The command's words after its VAR=value assignments."""
    while words and ASSIGNMENT.match(words[0]):
        words = words[1:]
    return words


def check_command(words, programs, inline):
    """None when the command names only real subcommands and flags, else what is wrong."""
    words = without_assignments(words)
    if not words or os.path.basename(words[0]) not in programs:
        return None
    name = os.path.basename(words[0])
    program = programs[name]
    chain, skip_value = [], False
    for word in words[1:]:
        for token in word.split("\\|") if inline else [word]:
            token = token.strip("[]").rstrip(".…")
            if not token:
                continue
            if not token.startswith("-") or NUMBER.match(token):
                subcommands, _ = program.help(chain)
                if skip_value:
                    skip_value = False
                elif subcommands:
                    # Before the last subcommand every plain word is one; a placeholder (SUBCOMMAND) stands
                    # for any, whose flags are then not known.
                    if token.isupper():
                        return None
                    if token not in subcommands:
                        return f"`{' '.join([name] + chain + [token])}`: no such subcommand"
                    chain.append(token)
                continue
            flag, has_value = token.partition("=")[0], "=" in token
            _, flags = program.help(chain)
            if flag not in flags:
                where = " ".join([name] + chain)
                return f"`{where}` has no flag {flag} (see `{where} --help`)"
            skip_value = flags[flag] and not has_value
    return None


def commands(path):
    """(line number, words, inline) of every command in the file's shell blocks and inline code."""
    fence = None
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            match = FENCE.match(line)
            if match:
                fence = (match.group(2).split() or [""])[0] if fence is None else None
                continue
            if fence is not None:
                text = line.strip()
                text = text[2:] if text.startswith("$ ") else text
                if fence in SHELL_FENCES and text and not text.startswith("#"):
                    for part in re.split(r"&&|\|\||;|\||\(|\)", text):
                        try:
                            words = shlex.split(part, comments=True)
                        except ValueError:
                            words = part.split()
                        yield number, words, False
                continue
            for span in [] if os.path.basename(path) in INLINE_UNCHECKED else INLINE_CODE.finditer(line):
                yield number, span.group(2).split(), True


def campaign_blocks(path):
    """(line number, text) of every ```json campaign block."""
    blocks, fence, start, text = [], None, 0, []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            match = FENCE.match(line)
            if match and fence is None:
                fence, start, text = match.group(2).split()[:2], number, []
            elif match:
                if fence == ["json", "campaign"]:
                    blocks.append((start, "".join(text)))
                fence = None
            elif fence is not None:
                text.append(line)
    return blocks


def check_campaign(path, number, text, fsidoe):
    with tempfile.TemporaryDirectory() as directory:
        spec = os.path.join(directory, "campaign.json")
        with open(spec, "w", encoding="utf-8") as f:
            f.write(text)
        run = subprocess.run([fsidoe, "design", spec, "--format", "json"], capture_output=True, text=True,
                             timeout=60, cwd=directory)
    if run.returncode == 0:
        return None
    return f"{path}:{number}: `fsidoe design` refuses the campaign: {(run.stderr or run.stdout).strip()}"


def check_links(path):
    problems, fence = [], False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if FENCE.match(line):
                fence = not fence
                continue
            for match in [] if fence else LINK.finditer(line):
                target = match.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                    continue
                resolved = os.path.join(os.path.dirname(path), target.partition("#")[0])
                if not os.path.exists(resolved):
                    problems.append(f"{path}:{number}: the link ({target}) points at nothing")
    return problems


def schema_words(node):
    """Every property name, allowed property name and enum value of a JSON Schema."""
    words = set()
    if isinstance(node, dict):
        words |= set(node.get("properties", {}))
        for key in ("enum",):
            words |= {v for v in node.get(key, []) if isinstance(v, str)}
        words |= {v for v in node.get("propertyNames", {}).get("enum", [])}
        for value in node.values():
            words |= schema_words(value)
    elif isinstance(node, list):
        for value in node:
            words |= schema_words(value)
    return words


def check_schema_keys(schema_path, reference):
    with open(schema_path, encoding="utf-8") as f:
        words = schema_words(json.load(f))
    with open(reference, encoding="utf-8") as f:
        text = f.read()
    shown = {w.strip('"') for span in INLINE_CODE.finditer(text) for w in re.split(r"[\s.,:{}\[\]()]+", span.group(2))}
    return [f"{reference}: the schema's `{word}` ({schema_path}) is not described"
            for word in sorted(words - shown)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fsidoe", required=True)
    parser.add_argument("--fsi-solve", required=True)
    parser.add_argument("--root", default=".")
    parser.add_argument("files", nargs="*")
    args = parser.parse_args()
    args.fsidoe, args.fsi_solve = os.path.abspath(args.fsidoe), os.path.abspath(args.fsi_solve)
    files = args.files
    if not files:
        docs = os.path.join(args.root, "docs")
        files = [os.path.join(args.root, "README.md")] + sorted(
            os.path.join(docs, name) for name in os.listdir(docs) if name.endswith(".md"))
    programs = {"fsidoe": Program(args.fsidoe), "fsi-solve": Program(args.fsi_solve)}
    problems, checked, campaigns = [], 0, 0
    for path in files:
        for number, words, inline in commands(path):
            problem = check_command(words, programs, inline)
            checked += any(os.path.basename(w) in programs for w in without_assignments(words)[:1])
            if problem:
                problems.append(f"{path}:{number}: {problem}")
        for number, text in campaign_blocks(path):
            campaigns += 1
            problem = check_campaign(path, number, text, args.fsidoe)
            if problem:
                problems.append(problem)
        problems += check_links(path)
    reference = os.path.join(args.root, "docs", "campaign.md")
    if os.path.normpath(reference) in map(os.path.normpath, files):
        problems += check_schema_keys(os.path.join(args.root, "campaigns", "schema.json"), reference)
    for problem in problems:
        print(problem)
    print(f"{len(files)} files, {checked} commands, {campaigns} campaigns: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
