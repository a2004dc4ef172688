"""python -m uavstudy.cli"""
import sys

from . import main

sys.exit(main())
