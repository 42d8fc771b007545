#!/usr/bin/env python3
"""docs/flags.md, generated from the binaries' own help, and the check that it has not drifted.

  /usr/bin/python3 scripts/flags_reference.py --write   # (re)write docs/flags.md
  /usr/bin/python3 scripts/flags_reference.py --check   # exit 1, naming what drifted

Both run `orientd --helpfull` and `orient --help`, `orient SUBCOMMAND --help` (default: the
binaries in build/bin; --orientd=PATH, --orient=PATH for others). ctest `docs.flags_reference`
runs --check on the binaries just built, so `make test` fails when a flag is added, removed or
renamed, or its type, default or help text changes, without docs/flags.md following.

Where each part of the page comes from:
  - orientd's own flags are those `--helpfull` lists under "Flags from FILE" for a FILE of this
    repository (server/src/main.cc, server/src/limits_flags.cc today); Abseil's and gRPC's are
    left out. Their help text and default come from `--helpfull`; their type from the
    `ABSL_FLAG(TYPE, NAME, ...)` declaration in that FILE, as `--helpfull` does not print types.
  - Which group a flag is in, the groups' order and the sentence of context above each table
    are written by hand, here, in ORIENTD_GROUPS. A flag of orientd's that no group names fails
    both --write and --check, so a new flag cannot go undocumented.
  - The CLI's subcommands come from `orient --help`; each one's flags, defaults and help text
    from `orient SUBCOMMAND --help`; their types from the declarations in the files
    `orient SUBCOMMAND --helpfull` (Abseil's own full help) names. Each subcommand's sentence
    of context is in CLI_INTROS; a subcommand without one fails like an ungrouped flag.
  - Every link in the page is checked: the file exists, and the #anchor is one of its headings.

--check regenerates the page in memory and compares it with docs/flags.md: it names each flag
whose row differs (missing, no longer a flag, type, default or help text changed), then prints
a unified diff, and exits 1. Exit 2: a binary could not be run or its help not be parsed.
Standard library only (run by Debian's /usr/bin/python3 under ctest).
"""

import argparse
import dataclasses
import difflib
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

REPO = Path(__file__).resolve().parent.parent
DOC = REPO / "docs" / "flags.md"
WRITE_COMMAND = "/usr/bin/python3 scripts/flags_reference.py --write"


# ---------------------------------------------------------------------------------------------
# The hand-written part: groups of orientd's flags, their order and a sentence of context each.
# Links are relative to docs/ (the page's folder) and are checked.
# ---------------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Group:
    title: str
    flags: Tuple[str, ...]
    intro: str


ORIENTD_GROUPS: Tuple[Group, ...] = (
    Group(
        "Listening and the size of a batch",
        ("listen", "max_batch", "max_message_bytes"),
        "Where orientd serves, and how much one request may carry. The default address is "
        "loopback only; `0.0.0.0:PORT` serves the network (the image and the Deployment do: "
        "[deploy.md](deploy.md#the-image)), and plaintext off loopback logs a loud warning "
        "([Security](#security), below). `Describe` tells clients `--max_batch` and "
        "`--max_message_bytes` (`orient describe` prints them); what a client gets past each "
        "one is in [reliability.md](reliability.md#limits).",
    ),
    Group(
        "Threads and buffers",
        ("worker_threads", "inline_samples", "tune_malloc"),
        "Which thread converts a batch, and how message buffers are kept. A batch of up to "
        "`--inline_samples` samples is converted on the gRPC thread that read it (a hand-off "
        "costs more than the conversion); a larger one goes to the `--worker_threads` pool, so "
        "no gRPC thread is held for long. In a container give `--worker_threads` the CPU "
        "limit, as the Deployment does ([deploy.md](deploy.md#kubernetes)): the default, one "
        "per CPU, would count the node's CPUs. What `--inline_samples` and `--tune_malloc` "
        "were measured to be worth: "
        "[performance.md](performance.md#the-service-buildbinorient_load).",
    ),
    Group(
        "Shutdown",
        ("shutdown_delay", "shutdown_grace"),
        "On SIGINT or SIGTERM health turns `NOT_SERVING` at once; new calls are still taken "
        "for `--shutdown_delay`; open streams are answered until their clients close them or "
        "`--shutdown_grace` (counted from the signal, the delay included) runs out; then each "
        "stream still open has every request it read answered and ends `UNAVAILABLE`, and "
        "orientd exits 0. In Kubernetes, `terminationGracePeriodSeconds` must cover the "
        "preStop hook, the grace and a 5 s backstop: "
        "[deploy.md](deploy.md#graceful-termination); under load: "
        "[reliability.md](reliability.md#shutdown-under-load).",
    ),
    Group(
        "Security",
        ("tls_cert", "tls_key", "tls_client_ca", "auth_token_file"),
        "All off by default: plaintext, no token. `--tls_cert` with `--tls_key` serves TLS "
        "only; `--tls_client_ca` adds mutual TLS; `--auth_token_file` asks every `orient.v1` "
        "call for a bearer token (gRPC health and reflection need none, so probes keep "
        "working). The files are read once, at start: a new certificate or token file needs a "
        "restart. A flag without its partner, or a file that is missing, empty or not PEM, "
        "exits 2 naming the flag. What is verified, the token file's format and the tests: "
        "[reliability.md](reliability.md#security); the clients' side: "
        "[Every subcommand](#every-subcommand), below.",
    ),
    Group(
        "Connection, stream and memory limits",
        (
            "max_streams",
            "stream_idle_timeout",
            "max_detect_samples",
            "max_streams_per_connection",
            "max_metadata_bytes",
            "keepalive_time",
            "keepalive_timeout",
            "min_client_ping_interval",
            "max_ping_strikes",
            "handshake_timeout",
            "max_connection_idle",
            "max_connection_age",
            "max_connection_age_grace",
            "max_memory_bytes",
            "max_threads",
        ),
        "What keeps one client, or many, from holding the server: open and idle streams, "
        "calls per connection, metadata, keepalive and ping abuse, handshakes, idle and old "
        "connections, and gRPC's resource quota. Connections are bounded in time rather than "
        "in number (Debian's gRPC 1.51 cannot bound their number). The start-up log line "
        "`event=serving` prints the values in force; what a client gets past each limit: "
        "[reliability.md](reliability.md#limits).",
    ),
    Group(
        "Descriptors and the listener watch",
        ("open_files", "listener_check_interval", "listener_check_failures"),
        "Debian's gRPC 1.51 stops accepting connections for good once `accept` fails with "
        "`EMFILE` (CVE-2023-4785), while the process and its health carry on. orientd raises "
        "its descriptor limit at start and probes its own port over loopback every "
        "`--listener_check_interval`; after `--listener_check_failures` failed probes in a "
        "row it exits with status 3, so that its supervisor restarts it: "
        "[reliability.md](reliability.md#cve-2023-4785-a-listener-that-dies-while-the-process-lives).",
    ),
    Group(
        "Metrics",
        ("metrics_listen",),
        "Prometheus metrics over HTTP, off by default: `127.0.0.1:9464` on a machine, "
        "`0.0.0.0:9464` in a container or pod (the image, compose and the Deployment pass it). "
        "A malformed address exits 2, a port that cannot be bound exits 1. The metrics, their "
        "labels and useful queries: [deploy.md](deploy.md#metrics); the logs, always on "
        "stderr: [deploy.md](deploy.md#logs).",
    ),
)

ORIENTD_INTRO = (
    "`orientd` is configured by flags alone. Its defaults are safe on a workstation: "
    "plaintext on loopback (`127.0.0.1:50051`), no token, no metrics. gRPC health (`SERVING` "
    "once ready) and server reflection are always on."
)

CLI_INTRO = (
    "`orient` converts nothing itself: every number comes from orientd. A flag that does not "
    "apply to the subcommand is refused (exit 2). The CSV format, bad rows and exit codes: "
    "[client/README.md](../client/README.md#orient-the-cli)."
)

# The flags every subcommand takes are listed once, under this heading.
CLI_COMMON_TITLE = "Every subcommand"
CLI_COMMON_INTRO = (
    "The server to talk to and how to balance over several "
    "([deploy.md](deploy.md#load-balancing)), and the connection's TLS and token, the "
    "clients' side of orientd's [Security](#security) flags."
)

CLI_INTROS: Dict[str, str] = {
    "convert": (
        "CSV in, CSV out, through one `ConvertStream`. `--continuous`, `--resample_hz` and "
        "`--max_gap` are the stream's options, the last two with `--time_column` "
        "([conventions.md](conventions.md#7-streams-continuous-timestamps-and-resampling))."
    ),
    "detect": (
        "The log goes to the server in one `Detect` call, which tries every reading of the "
        "orientations ([conventions.md §10](conventions.md#10-detect-which-convention-a-log-is-in-from-the-log-itself)). Columns are header names "
        "or 0-based indices; each file's time is its first column in ns unless "
        "`--orientation_time`/`--imu_time` and their units say otherwise. Any verdict exits 0: "
        "a script tests the verdict."
    ),
    "describe": (
        "The limits it prints are orientd's `--max_batch`, `--max_message_bytes`, "
        "`--max_streams`, `--stream_idle_timeout` and `--max_detect_samples`; `--json` prints the same for a script."
    ),
    "health": (
        "It asks gRPC health (`grpc.health.v1`), which needs no token, only TLS when the "
        "server has it; an answer other than `SERVING` exits 3. The image's `HEALTHCHECK` "
        "runs it ([deploy.md](deploy.md#the-image))."
    ),
}

PAGE_INTRO = f"""\
Every flag of `orientd` and of the `orient` CLI, with its type, default and help text.

This page is generated by `scripts/flags_reference.py` from the binaries' own help
(`orientd --helpfull`, `orient SUBCOMMAND --help`) and checked by `make test` (ctest
`docs.flags_reference`): a flag added, removed or changed without this page fails the test.
Do not edit the tables by hand. After changing a flag, run `{WRITE_COMMAND}`; the
sentences above each table are in that script.

Flags are Abseil's: `--name=value`; a bool is also `--name` or `--noname`; a duration is a
number and a unit (`500ms`, `10s`, `5m`, `2h`, `1h30m`), `0`, or `inf`; int is 32 bits,
int64 64. `--flagfile=FILE` reads flags from a file, one a line."""


# ---------------------------------------------------------------------------------------------
# Parsing the binaries' help.
# ---------------------------------------------------------------------------------------------


class HelpError(Exception):
    """A binary could not be run, or its help text was not in the expected format."""


@dataclasses.dataclass
class Flag:
    name: str
    default: str  # as the user types it: quotes of string defaults removed
    help: str  # whitespace normalised (the help's own line wrapping undone)
    type: str = ""
    source: Optional[Path] = None  # the file that defines it, for our own flags


@dataclasses.dataclass
class Section:
    path: str  # as --helpfull prints it, e.g. "work/main/server/src/main.cc"
    flags: List[Flag]


_SECTION_RE = re.compile(r"^\s*Flags from (?P<path>.+):\s*$")
_HELPFULL_FLAG_START_RE = re.compile(r"^(?P<indent> +)--[A-Za-z0-9_]+ \(")
# One flag of --helpfull, its lines joined: `--NAME (HELP); default: D;` and, when the flag was
# set, ` currently: C;`. HELP may hold parentheses and "; ", so it is matched greedily up to the
# last "); default: "; a quoted string default may hold ";".
_HELPFULL_FLAG_RE = re.compile(
    r"^--(?P<name>[A-Za-z0-9_]+) \((?P<help>.*)\); default: (?P<default>.*?);"
    r"(?: currently: (?P<current>.*?);)?$",
    re.S,
)


def _normalise(text: str) -> str:
    return " ".join(text.split())


def parse_helpfull(text: str) -> List[Section]:
    """Splits Abseil's --helpfull output into its "Flags from FILE:" sections."""
    sections: List[Section] = []
    entry: List[str] = []
    entry_indent = 0

    def finish_entry() -> None:
        nonlocal entry
        if not entry:
            return
        joined = " ".join(part.strip() for part in entry)
        m = _HELPFULL_FLAG_RE.match(joined)
        if not m:
            raise HelpError(f"cannot parse this --helpfull entry: {joined!r}")
        sections[-1].flags.append(
            Flag(m.group("name"), m.group("default"), _normalise(m.group("help")))
        )
        entry = []

    for line in text.splitlines():
        m = _SECTION_RE.match(line)
        if m:
            finish_entry()
            sections.append(Section(m.group("path").strip(), []))
            continue
        if not sections:
            continue  # the usage message before the first section
        if not line.strip():
            finish_entry()
            continue
        indent = len(line) - len(line.lstrip(" "))
        start = _HELPFULL_FLAG_START_RE.match(line)
        if start and (not entry or indent <= entry_indent):
            finish_entry()
            entry = [line]
            entry_indent = indent
        elif entry and indent > entry_indent:
            entry.append(line)  # the help or the default wrapped onto another line
        else:
            finish_entry()  # text outside the sections ("Try --helpfull ...")
    finish_entry()
    return sections


@dataclasses.dataclass
class Subcommand:
    name: str
    summary: str
    usage: str = ""
    flags: List[Flag] = dataclasses.field(default_factory=list)


_SUBCOMMAND_LINE_RE = re.compile(r"^  (?P<name>[a-z][a-z0-9_-]*) {2,}(?P<summary>\S.*)$")
_CLI_FLAG_RE = re.compile(r"^  --(?P<name>[A-Za-z0-9_]+)=(?P<default>.*)$")


def parse_cli_main_help(text: str) -> List[Subcommand]:
    """The "Subcommands:" table of `orient --help`."""
    subcommands: List[Subcommand] = []
    in_table = False
    for line in text.splitlines():
        if line.strip() == "Subcommands:":
            in_table = True
            continue
        if in_table:
            if not line.strip():
                break
            m = _SUBCOMMAND_LINE_RE.match(line)
            if not m:
                raise HelpError(f"cannot parse this subcommand line of `orient --help`: {line!r}")
            subcommands.append(Subcommand(m.group("name"), m.group("summary").strip()))
    if not subcommands:
        raise HelpError("`orient --help` lists no subcommands (no 'Subcommands:' table)")
    return subcommands


def parse_cli_subcommand_help(sub: Subcommand, text: str) -> None:
    """The usage line and the "Flags:" list of `orient SUBCOMMAND --help`:
    `  --NAME=DEFAULT` then the help, indented further, over one or more lines."""
    lines = text.splitlines()
    for line in lines:
        if line.startswith("Usage: "):
            sub.usage = line[len("Usage: "):].strip()
            break
    in_flags = False
    current: Optional[Flag] = None
    for line in lines:
        if line.strip() == "Flags:":
            in_flags = True
            continue
        if not in_flags:
            continue
        m = _CLI_FLAG_RE.match(line)
        if m:
            current = Flag(m.group("name"), m.group("default").strip(), "")
            sub.flags.append(current)
        elif line.startswith("   ") and line.strip() and current is not None:
            current.help = _normalise(current.help + " " + line)
        else:
            break  # a blank line or "Examples:" ends the list
    if not sub.usage or not sub.flags:
        raise HelpError(f"`orient {sub.name} --help` has no 'Usage:' line or no 'Flags:' list")


def run_help(binary: str, args: Sequence[str]) -> str:
    """The binary's stdout. Abseil's --helpfull exits 1 by design, so the exit code is not
    checked; the parsers above fail when the text is not help."""
    try:
        proc = subprocess.run(
            [binary, *args],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            timeout=60,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired) as e:
        raise HelpError(f"cannot run {binary} {' '.join(args)}: {e}") from e
    return proc.stdout.decode("utf-8", "replace")


# ---------------------------------------------------------------------------------------------
# Which flags are ours, and their types.
# ---------------------------------------------------------------------------------------------

_ABSL_FLAG_RE = re.compile(
    r"\bABSL_FLAG\(\s*(?P<type>[A-Za-z_:][A-Za-z0-9_:<> ]*?)\s*,\s*(?P<name>[A-Za-z0-9_]+)\s*,"
)
_TYPE_NAMES = {
    "std::string": "string",
    "bool": "bool",
    "int": "int",
    "int32_t": "int",
    "int64_t": "int64",
    "uint32_t": "uint32",
    "uint64_t": "uint64",
    "double": "double",
    "float": "float",
    "absl::Duration": "duration",
    "std::vector<std::string>": "list of strings",
}


def repo_file(helpfull_path: str) -> Optional[Path]:
    """The file of this repository that --helpfull's "Flags from PATH" names, or None (Abseil's
    and gRPC's own files). PATH is the compiler's file name with the leading "/" removed, so
    the longest suffix of at least two components that is a file here is taken."""
    parts = [p for p in Path(helpfull_path).parts if p not in ("/", ".")]
    for i in range(len(parts) - 1):
        candidate = REPO.joinpath(*parts[i:])
        if candidate.is_file():
            rel = candidate.relative_to(REPO)
            if rel.parts[0] in ("build",) or "third_party" in rel.parts:
                return None
            return candidate
    return None


def declared_types(source: Path) -> Dict[str, str]:
    """NAME -> the type of `ABSL_FLAG(TYPE, NAME, ...)` in `source`, in the page's words."""
    text = source.read_text(encoding="utf-8")
    return {
        m.group("name"): _TYPE_NAMES.get(_normalise(m.group("type")), _normalise(m.group("type")))
        for m in _ABSL_FLAG_RE.finditer(text)
    }


def own_flags(sections: List[Section], what: str) -> Tuple[List[Flag], List[str], List[str]]:
    """Our flags (type and source set), the foreign flags' names, and errors."""
    ours: List[Flag] = []
    foreign: List[str] = []
    errors: List[str] = []
    for section in sections:
        source = repo_file(section.path)
        if source is None:
            foreign.extend(f.name for f in section.flags)
            continue
        types = declared_types(source)
        rel = source.relative_to(REPO)
        for flag in section.flags:
            flag.source = rel
            flag.type = types.get(flag.name, "")
            if not flag.type:
                errors.append(
                    f"{what} --{flag.name}: no `ABSL_FLAG(TYPE, {flag.name}, ...)` in {rel}, "
                    "which --helpfull says defines it; the type column is read from there"
                )
            if flag.type == "string" and len(flag.default) >= 2 and flag.default[0] == '"' \
                    and flag.default[-1] == '"':
                flag.default = flag.default[1:-1]
            ours.append(flag)
    return ours, foreign, errors


# ---------------------------------------------------------------------------------------------
# Writing the page.
# ---------------------------------------------------------------------------------------------

# Parts of a help text shown as code: flag names, URLs, file paths.
_CODE_RE = re.compile(
    r"(?<![\w`-])--[a-z][a-z0-9_]*(?:=[^\s,;()`]*[^\s,;().`])?"
    r"|https?://[^\s,;()]*[^\s,;().]"
    r"|\b[\w.-]+(?:/[\w.-]+)+\.(?:h|cc|md|py|proto)\b"
)
_ESCAPE_RE = re.compile(r"([\\|*`<\[\]])")


def _escape(text: str) -> str:
    return _ESCAPE_RE.sub(r"\\\1", text)


def cell(text: str) -> str:
    """A help text as a Markdown table cell: flags, URLs and paths as code, the rest escaped."""
    out, pos = [], 0
    for m in _CODE_RE.finditer(text):
        out.append(_escape(text[pos:m.start()]))
        out.append(f"`{m.group(0)}`")
        pos = m.end()
    out.append(_escape(text[pos:]))
    return "".join(out)


def _binary_size(value: str) -> str:
    if not re.fullmatch(r"[0-9]+", value):
        return ""
    n = int(value)
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size and n % size == 0:
            return f" ({n // size} {unit})"
    return ""


def default_cell(flag: Flag) -> str:
    if flag.default == "":
        return "*empty*"
    fence = "``" if "`" in flag.default else "`"
    pad = " " if fence == "``" else ""
    hint = _binary_size(flag.default) if flag.name.endswith("_bytes") else ""
    return f"{fence}{pad}{flag.default}{pad}{fence}{hint}"


TABLE_HEAD = "| flag | type | default | what it does |\n| --- | --- | --- | --- |"


def table(flags: Sequence[Flag]) -> str:
    rows = [TABLE_HEAD]
    for f in flags:
        rows.append(f"| `--{f.name}` | {f.type or '?'} | {default_cell(f)} | {cell(f.help)} |")
    return "\n".join(rows)


def code_list(names: Sequence[str]) -> str:
    quoted = [f"`{n}`" for n in names]
    if len(quoted) <= 1:
        return "".join(quoted)
    return ", ".join(quoted[:-1]) + " and " + quoted[-1]


# A wrapped line must not start a list, heading, quote or table row.
_BLOCK_START_RE = re.compile(r"^(?:[-+*>|#]|\d+[.)])(?:\s|$)")


def para(text: str, width: int = 96) -> str:
    """A paragraph wrapped for the page's source (Markdown joins the lines again)."""
    # Code spans are not broken across lines: their spaces are held as NUL while wrapping.
    text = re.sub(r"`[^`]*`", lambda m: m.group(0).replace(" ", "\0"), _normalise(text))
    while True:
        lines = textwrap.wrap(text, width, break_long_words=False, break_on_hyphens=False)
        if not any(_BLOCK_START_RE.match(line) for line in lines[1:]) or width < 40:
            return "\n".join(lines).replace("\0", " ")
        width -= 1


ORIENTD_HEADING = "## `orientd`"
CLI_HEADING = "## `orient`, the CLI"


def render(orientd: List[Flag], foreign: List[str], subcommands: List[Subcommand]) -> str:
    by_name = {f.name: f for f in orientd}
    sources = sorted({str(f.source) for f in orientd})
    parts = ["# Flags", *PAGE_INTRO.split("\n\n"), ORIENTD_HEADING]
    parts.append(
        f"{ORIENTD_INTRO} Its own flags, below, are defined in {code_list(sources)}; "
        f"`orientd --helpfull` also lists Abseil's ({code_list(['--' + n for n in foreign])}), "
        "which are not repeated here."
    )
    for group in ORIENTD_GROUPS:
        parts.append(f"### {group.title}")
        parts.append(group.intro)
        parts.append(table([by_name[n] for n in group.flags if n in by_name]))

    parts.append(CLI_HEADING)
    parts.append(CLI_INTRO)
    common = [f.name for f in subcommands[0].flags
              if all(any(g.name == f.name for g in s.flags) for s in subcommands[1:])]
    if len(subcommands) > 1 and common:
        parts.append(f"### {CLI_COMMON_TITLE}")
        parts.append(CLI_COMMON_INTRO)
        parts.append(table([f for f in subcommands[0].flags if f.name in common]))
    else:
        common = []
    for sub in subcommands:
        parts.append(f"### `orient {sub.name}`")
        own = [f for f in sub.flags if f.name not in common]
        also = f" It also takes the flags of [{CLI_COMMON_TITLE}](#{slug(CLI_COMMON_TITLE)})." \
            if common else ""
        parts.append(
            f"{_escape(sub.summary[:1].upper() + sub.summary[1:])}: `{sub.usage}`. "
            f"{CLI_INTROS.get(sub.name, '')}{also}"
        )
        if own:
            parts.append(table(own))
    parts = [p if p.startswith(("#", "|")) else para(p) for p in parts]
    return "\n\n".join(parts) + "\n"


# ---------------------------------------------------------------------------------------------
# Checks: every flag in one group, every subcommand introduced, every link alive.
# ---------------------------------------------------------------------------------------------


def grouping_errors(orientd: List[Flag], subcommands: List[Subcommand]) -> List[str]:
    errors = []
    seen: Dict[str, str] = {}
    for group in ORIENTD_GROUPS:
        for name in group.flags:
            if name in seen:
                errors.append(
                    f"ORIENTD_GROUPS names --{name} twice ('{seen[name]}' and '{group.title}')"
                )
            seen[name] = group.title
    have = {f.name: f for f in orientd}
    for f in orientd:
        if f.name not in seen:
            errors.append(
                f"orientd --{f.name} (defined in {f.source}) is in no group: add it to one of "
                "ORIENTD_GROUPS in scripts/flags_reference.py (or to a new group with its own "
                "intro) so that docs/flags.md documents it"
            )
    for name, title in seen.items():
        if name not in have:
            errors.append(
                f"ORIENTD_GROUPS ('{title}') names --{name}, which `orientd --helpfull` does not "
                "list: remove or rename it in scripts/flags_reference.py"
            )
    names = {s.name for s in subcommands}
    for sub in subcommands:
        if sub.name not in CLI_INTROS:
            errors.append(
                f"orient {sub.name} has no intro: add a sentence for it to CLI_INTROS in "
                "scripts/flags_reference.py so that docs/flags.md documents it"
            )
    for name in CLI_INTROS:
        if name not in names:
            errors.append(
                f"CLI_INTROS has '{name}', which `orient --help` does not list: remove it"
            )
    return errors


def slug(heading: str) -> str:
    """GitHub's anchor for a Markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def anchors(markdown: str) -> set:
    result, counts = set(), {}
    in_fence = False
    for line in markdown.splitlines():
        if line.startswith("```"):
            in_fence = not in_fence
        m = re.match(r"^#{1,6} (.*?)#*\s*$", line)
        if m and not in_fence:
            base = slug(m.group(1))
            n = counts.get(base, 0)
            counts[base] = n + 1
            result.add(base if n == 0 else f"{base}-{n}")
    return result


def link_errors(page: str) -> List[str]:
    errors = []
    for target in sorted(set(re.findall(r"\]\(([^)\s]+)\)", page))):
        if re.match(r"^[a-z]+://", target):
            continue
        path, _, anchor = target.partition("#")
        if path:
            file = (DOC.parent / path).resolve()
            if not file.is_file():
                errors.append(f"link ({target}): {path} does not exist (relative to docs/)")
                continue
            text = file.read_text(encoding="utf-8")
        else:
            text = page
        if anchor and anchor not in anchors(text):
            errors.append(f"link ({target}): {path or 'docs/flags.md'} has no heading #{anchor}")
    return errors


# ---------------------------------------------------------------------------------------------
# Comparing the page with docs/flags.md row by row, to name what drifted.
# ---------------------------------------------------------------------------------------------

_ROW_RE = re.compile(r"^\| `--(?P<name>[A-Za-z0-9_]+)` \| (?P<type>.*?) \| (?P<default>.*?) \| "
                     r"(?P<help>.*) \|$")
_CODE_SPAN_RE = re.compile(r"(?<!\\)(`+) ?(.*?) ?\1")


def uncell(text: str) -> str:
    out, pos = [], 0
    for m in _CODE_SPAN_RE.finditer(text):
        out.append(re.sub(r"\\(.)", r"\1", text[pos:m.start()]))
        out.append(m.group(2))
        pos = m.end()
    out.append(re.sub(r"\\(.)", r"\1", text[pos:]))
    return "".join(out)


def rows(markdown: str) -> Dict[Tuple[str, str], Tuple[str, str, str]]:
    """(where, --name) -> (type, default, help) of every flag row; `where` is "orientd" or
    "orient SUBCOMMAND" ("orient, every subcommand")."""
    result = {}
    where = ""
    for line in markdown.splitlines():
        if line.startswith("## "):
            where = "orientd" if line == ORIENTD_HEADING else "orient" if line == CLI_HEADING \
                else line[3:]
        elif line.startswith("### ") and where.startswith("orient") and where != "orientd":
            title = line[4:].strip("`")
            where = title if title.startswith("orient ") else f"orient, {title.lower()}"
        m = _ROW_RE.match(line)
        if m:
            default = m.group("default")
            if default == "*empty*":
                default = ""
            else:
                default = re.sub(r" \(\d+ [KMG]iB\)$", "", default)
                default = uncell(default)
            result[(where, m.group("name"))] = (m.group("type"), default, uncell(m.group("help")))
    return result


def drift(expected: str, actual: str) -> List[str]:
    want, have = rows(expected), rows(actual)
    messages = []
    for key in want:
        where, name = key
        if key not in have:
            messages.append(f"{where} --{name}: not in docs/flags.md (a new or renamed flag)")
            continue
        for field, old, new in zip(("type", "default", "help text"), have[key], want[key]):
            if old != new:
                messages.append(
                    f"{where} --{name}: {field} changed: docs/flags.md has {old!r}, the binary "
                    f"says {new!r}"
                )
    for key in have:
        if key not in want:
            messages.append(
                f"{key[0]} --{key[1]}: in docs/flags.md, but the binary has no such flag there"
            )
    return messages


# ---------------------------------------------------------------------------------------------


def collect(orientd_bin: str, orient_bin: str):
    sections = parse_helpfull(run_help(orientd_bin, ["--helpfull"]))
    orientd, foreign, errors = own_flags(sections, "orientd")
    if not orientd:
        raise HelpError(f"`{orientd_bin} --helpfull` lists no flag from a file of this repository")

    subcommands = parse_cli_main_help(run_help(orient_bin, ["--help"]))
    for sub in subcommands:
        parse_cli_subcommand_help(sub, run_help(orient_bin, [sub.name, "--help"]))
    cli_sections = parse_helpfull(run_help(orient_bin, [subcommands[0].name, "--helpfull"]))
    cli_flags, _, cli_errors = own_flags(cli_sections, "orient")
    errors += cli_errors
    cli_by_name = {f.name: f for f in cli_flags}
    for sub in subcommands:
        for flag in sub.flags:
            declared = cli_by_name.get(flag.name)
            if declared is None:
                errors.append(
                    f"orient {sub.name} --{flag.name}: `orient {subcommands[0].name} --helpfull` "
                    "does not list it under a file of this repository, so its type is unknown"
                )
                continue
            flag.type, flag.source = declared.type, declared.source
    return orientd, foreign, subcommands, errors


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", action="store_true", help="write docs/flags.md")
    mode.add_argument("--check", action="store_true",
                      help="compare docs/flags.md with the binaries; exit 1 if it drifted")
    parser.add_argument("--orientd", default=str(REPO / "build" / "bin" / "orientd"))
    parser.add_argument("--orient", default=str(REPO / "build" / "bin" / "orient"))
    parser.add_argument("--doc", default=str(DOC), help="the page (default: docs/flags.md)")
    args = parser.parse_args(argv)
    doc = Path(args.doc)

    try:
        orientd, foreign, subcommands, errors = collect(args.orientd, args.orient)
    except HelpError as e:
        print(f"flags_reference: {e}", file=sys.stderr)
        return 2
    errors += grouping_errors(orientd, subcommands)
    page = render(orientd, foreign, subcommands)
    errors += link_errors(page)
    if errors:
        print("flags_reference: docs/flags.md cannot be generated:", file=sys.stderr)
        for e in errors:
            print(f"  - {e}", file=sys.stderr)
        return 1

    if args.write:
        doc.write_text(page, encoding="utf-8")
        print(f"flags_reference: wrote {os.path.relpath(doc)} ({len(orientd)} orientd flags, "
              f"{len(subcommands)} orient subcommands)")
        return 0

    current = doc.read_text(encoding="utf-8") if doc.is_file() else ""
    if current == page:
        print(f"flags_reference: {doc.name} matches orientd and orient "
              f"({len(orientd)} orientd flags, {len(subcommands)} orient subcommands)")
        return 0
    print(f"flags_reference: {doc} has drifted from the binaries:", file=sys.stderr)
    messages = drift(page, current) if current else [f"{doc} does not exist"]
    for m in messages or ["no flag row differs: the prose, the order or the layout does "
                          "(the group intros are in scripts/flags_reference.py)"]:
        print(f"  - {m}", file=sys.stderr)
    print("\nThe page as generated (+) against docs/flags.md (-):", file=sys.stderr)
    sys.stderr.writelines(difflib.unified_diff(
        current.splitlines(keepends=True), page.splitlines(keepends=True),
        fromfile="docs/flags.md", tofile="generated", n=1))
    print(f"\nTo update it: {WRITE_COMMAND} (with the same --orientd and --orient), and "
          "review the diff.", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
