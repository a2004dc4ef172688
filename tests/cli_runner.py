"""The command line run in-process for the tests: its exit status, standard output and error."""
from uavstudy.cli import main


def run_cli(capsys, *argv):
    """``main(argv)``, with argparse's refusals (``SystemExit``) read as their exit status."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse refuses a value before the command runs
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err
