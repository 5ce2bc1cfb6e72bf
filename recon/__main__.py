"""``python -m recon`` is the ``recon`` command."""

from recon.cli import console_main

console_main()
