# SPDX-License-Identifier: MIT
"""`python3 -m gics.dataset`: the tasks live in gics.dataset._worker, so they pickle by
reference and each worker process keeps its solvers there between tasks."""

import sys

from gics.dataset._cli import main

sys.exit(main())
