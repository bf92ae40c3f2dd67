# tests/post_fixture.sh -- sourced by tests/post_study.sh and tests/post_uncertainty.sh:
# build a study database the way dfsph-sweep does (the shared contract, schema version
# 1, docs/guide.md), so that the dfsph-post tests do not depend on the sweep. Only the
# sqlite3 command-line tool is used; text columns (config, overrides) are read from
# files with readfile(). Also the tests' reporting: pass, flunk (sets fail=1), expect.

pass() { echo "  $1  ok"; }
flunk() { echo "  $1  FAIL"; fail=1; }
expect() { if [ "$2" = "$3" ]; then pass "$1: $2"; else flunk "$1: $2 (expected $3)"; fi; }

# post_db_create DB NAME: an empty study database (WAL mode, schema version 1)
post_db_create() {
    local db=$1 name=$2
    rm -f "$db" "$db-wal" "$db-shm"
    sqlite3 "$db" >/dev/null <<SQL
PRAGMA journal_mode = WAL;
CREATE TABLE schema_version (version INTEGER NOT NULL);
INSERT INTO schema_version VALUES (1);
CREATE TABLE study (name TEXT NOT NULL, study_file TEXT NOT NULL, base_scene TEXT NOT NULL,
                    preset TEXT NOT NULL, created_at TEXT NOT NULL);
INSERT INTO study VALUES ('$name', 'tests/post_study.sh', 'flume', 'tiny', '2024-01-01T00:00:00Z');
CREATE TABLE cases (
  id          TEXT PRIMARY KEY,
  theta_deg   REAL,
  hc_m        REAL,
  kind        TEXT,
  axes        TEXT NOT NULL DEFAULT '',
  overrides   TEXT NOT NULL,
  config      TEXT NOT NULL,
  status      TEXT NOT NULL CHECK (status IN ('pending','running','done','failed','interrupted')),
  attempts    INTEGER NOT NULL DEFAULT 0,
  pid INTEGER, host TEXT, started_at TEXT, finished_at TEXT, wall_s REAL,
  run_dir     TEXT NOT NULL,
  exit_code INTEGER, error TEXT,
  sim_time REAL, end_time REAL
);
SQL
}

# post_db_add_case DB ID THETA HC KIND STATUS RUN_DIR OVERRIDES_FILE CONFIG_FILE WALL [ERROR]
# THETA, HC, WALL: a number or NULL; KIND: free, closed, open or NULL.
post_db_add_case() {
    local db=$1 id=$2 theta=$3 hc=$4 kind=$5 status=$6 run_dir=$7 ov=$8 cf=$9 wall=${10} err=${11:-}
    local k="NULL" e="NULL"
    [ "$kind" = NULL ] || k="'$kind'"
    [ -z "$err" ] || e="'$err'"
    sqlite3 "$db" "INSERT INTO cases (id, theta_deg, hc_m, kind, axes, overrides, config, status, attempts,
                   wall_s, run_dir, error, end_time)
                   VALUES ('$id', $theta, $hc, $k, 'theta=$theta
hc=$hc', CAST(readfile('$ov') AS TEXT), CAST(readfile('$cf') AS TEXT), '$status', 1, $wall, '$run_dir', $e, NULL);"
}

# post_dump DB: dfsph-post's tables, for comparing two runs
post_dump() {
    sqlite3 "$1" ".dump post_info post_cases metrics metric_notes fits fit_values jump_models case_series" \
        "SELECT * FROM table2;"
}
