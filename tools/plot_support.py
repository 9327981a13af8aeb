"""What the plotting scripts share: finding an interpreter that has matplotlib.

Debian's python3-matplotlib (and python3-numpy) belong to /usr/bin/python3; a python3 from
pyenv or a venv earlier on PATH may not see them. Then the script re-runs itself once with
/usr/bin/python3, and if that cannot import them either it exits with one message saying
what to install.
"""
import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"


def import_pyplot(script):
    """matplotlib.pyplot with the Agg backend, or re-exec / exit as described above."""
    try:
        import numpy  # noqa: F401  (the trajectory figures need it; fail here, not later)
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        return plt
    except ImportError:
        if (os.path.exists(SYSTEM_PYTHON)
                and os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON)
                and not os.environ.get("OMNITRAJ_PLOT_REEXEC")):
            os.environ["OMNITRAJ_PLOT_REEXEC"] = "1"
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + sys.argv)
        sys.exit(f"{script}: {sys.executable} cannot import matplotlib and numpy; install "
                 "Debian's python3-matplotlib (apt-get install python3-matplotlib) and run the "
                 f"script with {SYSTEM_PYTHON}")
