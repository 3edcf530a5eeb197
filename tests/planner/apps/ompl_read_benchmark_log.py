#!/usr/bin/python3
"""Loads OMPL benchmark logs into SQLite the way OMPL 1.5.2's scripts/ompl_benchmark_statistics.py
(readBenchmarkLog) does -- the same line-by-line reads, expected tokens, tables and columns, so a log
this accepts is one Planner Arena accepts -- then prints what the tests compare:

    experiment <name> <runcount> <version> <seed> <timelimit> <memorylimit> <hostname>
    planner <name> <settings lines>
    enum status <value> <description>            (one per value)
    run <planner> <col>=<value> ...              (one per run, every column of the runs table)

usage: /usr/bin/python3 ompl_read_benchmark_log.py LOG...   (exit 1 with the reason on a bad log)
"""
import sqlite3
import sys


def read_value(f, index, expected):
    pos = f.tell()
    tokens = f.readline().split()
    for i, token in (expected or {}).items():
        if not tokens or tokens[i] != token:
            f.seek(pos)
            return None
    return tokens[index]


def required(name, f, index, expected=None):
    v = read_value(f, index, expected)
    if v is None:
        raise Exception("Unable to read " + name)
    return v


def multiline(f, required_block):
    pos = f.tell()
    line = f.readline()
    if not line.startswith("<<<|"):
        if required_block:
            raise Exception("Expected prefix <<<| was not found")
        f.seek(pos)
        return None
    value = ""
    line = f.readline()
    while not line.startswith("|>>>"):
        if line == "":
            raise Exception("Expected token |>>> missing")
        value += line
        line = f.readline()
    return value


def read_benchmark_log(c, filename):
    f = open(filename, "r")
    pos = f.tell()
    lib = read_value(f, 0, {1: "version"}) or "OMPL"
    f.seek(pos)
    version = " ".join([lib, read_value(f, -1, {1: "version"}) or "0.0.0"])
    expname = required("experiment name", f, -1, {0: "Experiment"})
    nprops = int(read_value(f, 0, {-2: "experiment", -1: "properties"}) or 0)
    expprops = {}
    for _ in range(nprops):
        entry = f.readline().strip().split(" = ")
        name_type = entry[0].split(" ")
        expprops["".join(name_type[:-1]).replace("-", "_")] = (entry[1], name_type[-1])
    c.execute("PRAGMA table_info(experiments)")
    cols = [col[1] for col in c.fetchall()]
    for name in sorted(expprops):
        if name not in cols:
            c.execute("ALTER TABLE experiments ADD %s %s" % (name, expprops[name][1]))
    hostname = required("hostname", f, -1, {0: "Running"})
    line = f.readline()
    if not line.startswith("Starting"):
        raise Exception("Expected prefix Starting was not found")
    date = " ".join(line.split()[2:])
    setup = multiline(f, True)
    cpuinfo = multiline(f, False)
    seed = required("random seed", f, 0, {-2: "random", -1: "seed"})
    timelimit = float(required("time limit", f, 0, {-3: "seconds", -2: "per", -1: "run"}))
    memlimit = float(required("memory limit", f, 0, {-3: "MB", -2: "per", -1: "run"}))
    runs = read_value(f, 0, {-3: "runs", -2: "per", -1: "planner"})
    nruns = int(runs) if runs is not None else -1
    totaltime = float(required("total time", f, 0, {-3: "collect", -2: "the", -1: "data"}))
    nenums = int(read_value(f, 0, {-2: "enum"}) or 0)
    for _ in range(nenums):
        enum = f.readline()[:-1].split("|")
        c.execute('SELECT * FROM enums WHERE name IS "%s"' % enum[0])
        if c.fetchone() is None:
            for j in range(len(enum) - 1):
                c.execute("INSERT INTO enums VALUES (?,?,?)", (enum[0], j, enum[j + 1]))
    names = ["name", "totaltime", "timelimit", "memorylimit", "runcount", "version", "hostname", "cpuinfo",
             "date", "seed", "setup"] + list(expprops)
    values = [expname, totaltime, timelimit, memlimit, nruns, version, hostname, cpuinfo, date, seed,
              setup] + [expprops[n][0] for n in expprops]
    c.execute("INSERT INTO experiments (" + ",".join(names) + ") VALUES (" + ",".join("?" * len(values)) + ")",
              values)
    experiment_id = c.lastrowid
    nplanners = int(required("planner count", f, 0, {-1: "planners"}))
    for _ in range(nplanners):
        planner = f.readline()[:-1]
        ncommon = int(f.readline().split()[0])
        settings = ""
        for _ in range(ncommon):
            settings = settings + f.readline() + ";"
        c.execute("SELECT id FROM plannerConfigs WHERE (name=? AND settings=?)", (planner, settings))
        p = c.fetchone()
        if p is None:
            c.execute("INSERT INTO plannerConfigs VALUES (?,?,?)", (None, planner, settings))
            planner_id = c.lastrowid
        else:
            planner_id = p[0]
        c.execute("PRAGMA table_info(runs)")
        cols = [col[1] for col in c.fetchall()]
        nproperties = int(f.readline().split()[0])
        props = ["experimentid", "plannerid"]
        for _ in range(nproperties):
            field = f.readline().split()
            name = "_".join(field[:-1])
            if name not in cols:
                c.execute("ALTER TABLE runs ADD %s %s" % (name, field[-1]))
            props.append(name)
        insert = "INSERT INTO runs (" + ",".join(props) + ") VALUES (" + ",".join("?" * len(props)) + ")"
        nr = int(f.readline().split()[0])
        for _ in range(nr):
            row = tuple([experiment_id, planner_id] +
                        [None if not x or x == "nan" or x == "inf" else x for x in f.readline().split("; ")[:-1]])
            c.execute(insert, row)
        nxt = f.readline().strip()
        if nxt != ".":
            raise Exception("progress properties are not expected in rcap's logs: " + nxt)
    f.close()


def main(paths):
    conn = sqlite3.connect(":memory:")
    c = conn.cursor()
    c.execute("PRAGMA FOREIGN_KEYS = ON")
    c.executescript("""CREATE TABLE experiments
        (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512), totaltime REAL, timelimit REAL,
        memorylimit REAL, runcount INTEGER, version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
        date DATETIME, seed VARCHAR(24), setup TEXT);
        CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
        CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
        CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
        FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
        FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
        CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
        FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE)""")
    try:
        for p in paths:
            read_benchmark_log(c, p)
    except Exception as e:  # noqa: BLE001 -- the reason is the output
        print("bad log: %s: %s" % (type(e).__name__, e))
        return 1
    conn.commit()
    for row in c.execute("SELECT name, runcount, version, seed, timelimit, memorylimit, hostname FROM experiments"):
        print("experiment " + " ".join(str(x) for x in row))
    for name, settings in c.execute("SELECT name, settings FROM plannerConfigs").fetchall():
        print("planner %s %s" % (name, settings.replace("\n", "")))
    for row in c.execute("SELECT name, value, description FROM enums ORDER BY value"):
        print("enum %s %d %s" % row)
    c.execute("SELECT plannerConfigs.name, runs.* FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id")
    cols = [d[0] for d in c.description]
    for row in c.fetchall():
        print("run " + row[0] + " " + " ".join("%s=%s" % (k, v) for k, v in zip(cols[1:], row[1:])))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
