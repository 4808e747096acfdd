"""install_consumer: the installed Python package loads the consumer's file (argv[1]) and prints
its own version, the file's hmco_version and the run count."""
import sys

import hmco

ds = hmco.load(sys.argv[1])
print(hmco.__version__, ds.attrs["hmco_version"], ds.sizes["run"])
