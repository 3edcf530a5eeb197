# rcap statistics library (filled in by the stats work).
