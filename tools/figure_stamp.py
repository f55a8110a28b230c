"""The stamp in the corner of every figure: date, machine and commit (tools/plot_*.py)."""
import os


def stamp():
    """'date, machine, commit' for the corner of every figure."""
    import datetime
    import platform
    import subprocess
    try:
        commit = subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(__file__)), "rev-parse", "--short", "HEAD"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout.strip()
    except OSError:
        commit = ""
    cpu = ""
    try:
        cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "")
    except OSError:
        pass
    return f"{datetime.date.today().isoformat()}, {cpu or platform.machine()} ({os.cpu_count()} cores), commit {commit or '?'}"
