"""What every command-line entry point shares: its exit."""
import os
import sys

EXIT_BROKEN_PIPE = 141       # 128 + SIGPIPE, what a shell tool exits with when its reader has gone


def run(main):
    """Exit with main()'s code; quietly, with EXIT_BROKEN_PIPE, where the reader of stdout
    has gone (`... | head`), instead of a BrokenPipeError traceback.

    Parameters
    ----------
    main : callable
        The entry point's main(), returning its exit code.

    Returns
    -------
    None
        Never: raises SystemExit.
    """
    try:
        code = main()
        sys.stdout.flush()
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # no second error at exit
        code = EXIT_BROKEN_PIPE
    sys.exit(code)
