#!/usr/bin/python3
"""Every scenario key, every study-file key and every CLI option of every `delam` subcommand is
mentioned in some docs/**/*.md.

usage: check_docs_complete.py DELAM SOURCE_DIR

Keys come from the readers' sources (scenario/src/*.cpp: every key a TomlTable accessor or a
validation helper reads; study/src/study_file.cpp: its allowed-key sets and accessors). So that
this extraction cannot silently miss a key, every key of every shipped scenario and study file
(inputs/) must be among the extracted ones. Options come from `delam ... --help` (CLI11), for
every subcommand, recursively. A key counts as documented when it appears as `key = ...`, in
backticks, or as a dotted path component (`table.key`); an option when `--option` (or `-o`)
appears as a word. Exit status 1 names everything missing.
"""
import pathlib
import re
import subprocess
import sys
import tomllib

failures = []


def fail(msg):
    failures.append(msg)


def docs_text(source):
    files = sorted((source / "docs").rglob("*.md"))
    if not files:
        fail("no docs/**/*.md found")
    return "\n".join(p.read_text() for p in files)


# ------------------------------------------------------------------ keys read by the sources
ACCESSORS = r"(?:read_vec2|pos|nonneg|positive|steps|check_diameter|number|integer|string|boolean|numbers|choice|table|tables|has)"


def scenario_keys(source):
    keys = set()
    for name in ("scenario/src/scenario.cpp", "scenario/src/particle_field.cpp"):
        text = (source / name).read_text()
        keys |= set(re.findall(ACCESSORS + r'\(\s*(?:\*?\w+\s*,\s*)?"([A-Za-z_][A-Za-z0-9_]*)"', text))
        keys |= set(re.findall(r'std::pair\{"([A-Za-z_][A-Za-z0-9_]*)"', text))
        for block in re.findall(r'for \((?:const )?(?:char\*|auto) (?:key|k) : \{([^}]*)\}', text):
            keys |= set(re.findall(r'"([A-Za-z_][A-Za-z0-9_]*)"', block))
    return keys


def study_keys(source):
    text = (source / "study/src/study_file.cpp").read_text()
    keys = set()
    for block in re.findall(r'allowed\s*=\s*\{([^}]*)\}', text):
        keys |= set(re.findall(r'"([A-Za-z_][A-Za-z0-9_]*)"', block))
    keys |= set(re.findall(r'(?:\b[rtgmp]\.|->)(?:string|boolean|integer|number|choice|table|tables|has)'
                           r'\(\s*"([A-Za-z_][A-Za-z0-9_]*)"', text))
    return keys


def toml_keys(table, skip=()):
    """Every key name of a parsed TOML document, nested tables and arrays of tables included."""
    out = set()
    for k, v in table.items():
        out.add(k)
        if k in skip:
            continue
        if isinstance(v, dict):
            out |= toml_keys(v, skip)
        elif isinstance(v, list) and v and all(isinstance(e, dict) for e in v):
            for e in v:
                out |= toml_keys(e, skip)
    return out


def shipped_scenario_files(source):
    files = sorted((source / "inputs").glob("*.toml"))
    files += sorted((source / "inputs" / "studies").glob("*-base.toml"))
    return files


def shipped_study_files(source):
    return [p for p in sorted((source / "inputs" / "studies").glob("*.toml"))
            if not p.name.endswith("-base.toml")]


def documented_key(key, text):
    k = re.escape(key)
    return re.search(rf'(^|[\s`.\["{{]){k}(\s*=|`|\]|"|\.[a-z])', text, re.M) is not None


# ------------------------------------------------------------------ CLI options
def run_help(delam, words):
    r = subprocess.run([delam, *words, "--help"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        fail(f"`delam {' '.join(words)} --help` exited {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def parse_help(text):
    """(options, subcommands) of one CLI11 help text."""
    options, subcommands, section = set(), [], None
    for line in text.splitlines():
        head = line.strip()
        if re.fullmatch(r"[A-Za-z ]+:", head) and not line.startswith(" "):
            section = head[:-1].upper()  # CLI11: "Options:", "Subcommands:", "Positionals:"
            continue
        if not head:
            continue
        if section == "OPTIONS" and line.startswith(" ") and head.startswith("-"):
            spec = re.split(r"\s{2,}", head)[0]  # "-o,     --output TEXT" / "--np UINT:..."
            for opt in re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", spec):
                if opt not in ("-h", "--help"):
                    options.add(opt)
        elif section == "SUBCOMMANDS" and re.match(r"\s{2}\S", line):
            subcommands.append(head.split()[0])
    return options, subcommands


def cli_options(delam):
    """{("coarse", "run"): {"--steps", ...}, ...} for every subcommand, recursively; the top
    level's own options under ()."""
    out, todo = {}, [()]
    while todo:
        words = todo.pop()
        options, subs = parse_help(run_help(delam, list(words)))
        out[words] = options
        todo += [words + (s,) for s in subs]
    return out


def documented_option(opt, text):
    return re.search(rf"(?<![\w-]){re.escape(opt)}(?![\w-])", text) is not None


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    delam, source = sys.argv[1], pathlib.Path(sys.argv[2])
    text = docs_text(source)

    skeys = scenario_keys(source)
    shipped = set()
    for p in shipped_scenario_files(source):
        shipped |= toml_keys(tomllib.loads(p.read_text()))
    for k in sorted(shipped - skeys):
        fail(f"scenario key {k} (in a shipped scenario) is not found by the extractor in "
             f"scenario/src: update tests/docs/check_docs_complete.py")
    for k in sorted(skeys):
        if not documented_key(k, text):
            fail(f"scenario key {k} is not documented in docs/**/*.md (docs/scenario.md)")

    tkeys = study_keys(source)
    shipped = set()
    for p in shipped_study_files(source):
        shipped |= toml_keys(tomllib.loads(p.read_text()), skip=("axes", "scenario", "tolerances"))
    for k in sorted(shipped - tkeys):
        fail(f"study key {k} (in a shipped study) is not found by the extractor in "
             f"study/src/study_file.cpp: update tests/docs/check_docs_complete.py")
    for k in sorted(tkeys):
        if not documented_key(k, text):
            fail(f"study key {k} is not documented in docs/**/*.md (docs/study-file.md)")

    commands = cli_options(delam)
    n_options = 0
    for words, options in sorted(commands.items()):
        for opt in sorted(options):
            n_options += 1
            if not documented_option(opt, text):
                fail(f"option {opt} of `delam {' '.join(words)}` is not documented in "
                     f"docs/**/*.md (docs/commands/)")

    if len(skeys) < 50 or len(tkeys) < 20 or len(commands) < 15 or n_options < 50:
        fail(f"too few found to be complete: {len(skeys)} scenario keys, {len(tkeys)} study keys, "
             f"{len(commands)} commands, {n_options} options")
    for f in failures:
        print("FAIL:", f)
    print(f"checked {len(skeys)} scenario keys, {len(tkeys)} study keys, {n_options} options of "
          f"{len(commands)} commands against docs/**/*.md: {len(failures)} missing")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
