"""scripts/flags_reference.py: its parser of Abseil's --helpfull, and that --check fails, naming
the flag, when docs/flags.md drifts or a flag of orientd's is in no group.

Run by ctest (docs.flags_reference_script) with ORIENTD and ORIENT_CLI set to the binaries just
built; standard library only.
"""

import contextlib
import importlib.util
import io
import os
import stat
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("flags_reference",
                                               REPO / "scripts" / "flags_reference.py")
fr = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fr)

ORIENTD = os.environ.get("ORIENTD", str(REPO / "build" / "bin" / "orientd"))
ORIENT_CLI = os.environ.get("ORIENT_CLI", str(REPO / "build" / "bin" / "orient"))

HELPFULL = """\
orientd: The Orient orientation-conversion gRPC server.

  Flags from ./absl/flags/parse.cc:
    --flagfile (comma-separated list of files to load flags from); default: ;

  Flags from some/checkout/server/src/main.cc:
    --listen (Address to listen on, HOST:PORT. Loopback by default; 0.0.0.0:PORT
      to serve the network.); default: "127.0.0.1:50051";
    --max_connection_age (A connection older than this gets GOAWAY; its calls
      have --max_connection_age_grace more.); default: 2h;
    --odd (Help (with parentheses); and a semicolon.); default: "a;b"; currently: "c";
    --wrapped (A help whose line
      --starts_with_a_flag (in parentheses).);
      default: 16777216;

Try --helpfull to get a list of all flags or --help=substring shows help for
flags which include specified substring in either in the name, or description or
path.
"""


def run_main(*args):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = fr.main(list(args))
    return code, err.getvalue()


class ParseHelpfull(unittest.TestCase):
    def test_sections_multiline_help_and_quoted_defaults(self):
        sections = fr.parse_helpfull(HELPFULL)
        self.assertEqual([s.path for s in sections],
                         ["./absl/flags/parse.cc", "some/checkout/server/src/main.cc"])
        self.assertEqual(sections[0].flags[0].default, "")
        flags = {f.name: f for f in sections[1].flags}
        self.assertEqual(list(flags), ["listen", "max_connection_age", "odd", "wrapped"])
        self.assertEqual(flags["listen"].help,
                         "Address to listen on, HOST:PORT. Loopback by default; 0.0.0.0:PORT "
                         "to serve the network.")
        self.assertEqual(flags["listen"].default, '"127.0.0.1:50051"')
        self.assertEqual(flags["max_connection_age"].help,
                         "A connection older than this gets GOAWAY; its calls have "
                         "--max_connection_age_grace more.")
        self.assertEqual(flags["odd"].help, "Help (with parentheses); and a semicolon.")
        self.assertEqual(flags["odd"].default, '"a;b"')
        self.assertEqual(flags["wrapped"].help,
                         "A help whose line --starts_with_a_flag (in parentheses).")
        self.assertEqual(flags["wrapped"].default, "16777216")

    def test_repo_files_are_ours_and_abseils_are_not(self):
        self.assertEqual(fr.repo_file("some/checkout/server/src/main.cc"),
                         REPO / "server" / "src" / "main.cc")
        self.assertIsNone(fr.repo_file("./absl/flags/parse.cc"))


class Cells(unittest.TestCase):
    def test_a_cell_reads_back_as_the_help_text(self):
        for text in ["grid t_k = round(k*1e9/F) ns | pipes [and] `ticks` <b>",
                     "see orient/server/malloc_tuning.h and http://IPV4:PORT/metrics, e.g.",
                     "orient --lb=round_robin stop; --shutdown_grace."]:
            self.assertEqual(fr.uncell(fr.cell(text)), text)


SUBCOMMANDS = [fr.Subcommand(name, "") for name in fr.CLI_INTROS]


class Grouping(unittest.TestCase):
    def test_a_flag_in_no_group_is_an_error_naming_it(self):
        flags = [fr.Flag(n, "0", "h", "int", Path("server/src/main.cc"))
                 for g in fr.ORIENTD_GROUPS for n in g.flags]
        self.assertEqual(fr.grouping_errors(flags, SUBCOMMANDS), [])
        flags.append(fr.Flag("brand_new", "0", "h", "int", Path("server/src/main.cc")))
        errors = fr.grouping_errors(flags, SUBCOMMANDS)
        self.assertEqual(len(errors), 1)
        self.assertIn("orientd --brand_new (defined in server/src/main.cc) is in no group",
                      errors[0])

    def test_a_group_naming_a_flag_orientd_lacks_is_an_error(self):
        flags = [fr.Flag(n, "0", "h", "int", Path("server/src/main.cc"))
                 for g in fr.ORIENTD_GROUPS for n in g.flags if n != "listen"]
        errors = fr.grouping_errors(flags, SUBCOMMANDS)
        self.assertEqual(len(errors), 1)
        self.assertIn("names --listen, which `orientd --helpfull` does not list", errors[0])

    def test_a_subcommand_without_an_intro_is_an_error_naming_it(self):
        flags = [fr.Flag(n, "0", "h", "int", Path("server/src/main.cc"))
                 for g in fr.ORIENTD_GROUPS for n in g.flags]
        errors = fr.grouping_errors(flags, SUBCOMMANDS + [fr.Subcommand("replay", "")])
        self.assertEqual(len(errors), 1)
        self.assertIn("orient replay has no intro", errors[0])


@unittest.skipUnless(os.access(ORIENTD, os.X_OK) and os.access(ORIENT_CLI, os.X_OK),
                     "needs the built orientd and orient")
class Check(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.doc = Path(self.tmp.name) / "flags.md"
        code, err = run_main("--write", f"--orientd={ORIENTD}", f"--orient={ORIENT_CLI}",
                             f"--doc={self.doc}")
        self.assertEqual(code, 0, err)

    def tearDown(self):
        self.tmp.cleanup()

    def check(self, orientd=ORIENTD):
        return run_main("--check", f"--orientd={orientd}", f"--orient={ORIENT_CLI}",
                        f"--doc={self.doc}")

    def edit(self, old, new):
        text = self.doc.read_text()
        self.assertIn(old, text)
        self.doc.write_text(text.replace(old, new, 1))

    def test_a_fresh_page_passes(self):
        self.assertEqual(self.check()[0], 0)

    def test_a_changed_default_fails_naming_the_flag(self):
        self.edit("| `--max_batch` | int | `65536` |", "| `--max_batch` | int | `8192` |")
        code, err = self.check()
        self.assertEqual(code, 1)
        self.assertIn("orientd --max_batch: default changed: docs/flags.md has '8192', the "
                      "binary says '65536'", err)

    def test_a_changed_help_text_fails_naming_the_flag(self):
        self.edit("the input CSV file; - for stdin", "the input file")
        code, err = self.check()
        self.assertEqual(code, 1)
        self.assertIn("orient convert --input: help text changed", err)

    def test_a_missing_flag_fails_naming_it(self):
        text = self.doc.read_text().splitlines(keepends=True)
        self.doc.write_text("".join(l for l in text if not l.startswith("| `--tls_client_ca`")))
        code, err = self.check()
        self.assertEqual(code, 1)
        self.assertIn("orientd --tls_client_ca: not in docs/flags.md", err)

    def test_edited_prose_fails(self):
        self.edit("### Shutdown\n\n", "### Shutdown\n\nA sentence added by hand.\n\n")
        code, err = self.check()
        self.assertEqual(code, 1)
        self.assertIn("no flag row differs", err)

    def test_a_new_orientd_flag_in_no_group_fails_naming_it(self):
        # orientd with one more flag in main.cc's section of --helpfull.
        fake = Path(self.tmp.name) / "orientd"
        fake.write_text(
            "#!/bin/sh\n"
            f"'{ORIENTD}' --helpfull | sed 's|^\\(  Flags from .*server/src/main.cc:\\)$|"
            "\\1\\n    --brand_new (Something new.); default: 1;|'\n")
        fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
        code, err = self.check(orientd=str(fake))
        self.assertEqual(code, 1)
        self.assertIn("orientd --brand_new (defined in server/src/main.cc) is in no group", err)


if __name__ == "__main__":
    unittest.main()
