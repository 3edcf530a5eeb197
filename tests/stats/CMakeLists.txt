# Tests of stats/ (filled in by the stats work).
