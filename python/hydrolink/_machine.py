"""What machine a measurement ran on, for reports and benchmarks."""

from __future__ import annotations

import os
import platform


def cpu() -> str:
    """The CPU's model name (Linux), else the platform's word for it."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def describe() -> str:
    return f"{cpu()}, {os.cpu_count()} cores, Python {platform.python_version()}"
