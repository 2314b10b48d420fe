import sys

from lfd_drake.cli import main

sys.exit(main())
