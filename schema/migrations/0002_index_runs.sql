-- isopart schema version 2: a log of indexing runs (shown by `isopart info`) and a label
-- index for class-filtered listing and queries.

CREATE TABLE index_runs (
  run_id          INTEGER PRIMARY KEY,
  finished_at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  indexed         INTEGER NOT NULL,
  skipped         INTEGER NOT NULL,
  failed          INTEGER NOT NULL,
  interrupted     INTEGER NOT NULL,  -- 1 when stopped by a signal before the end
  seconds         REAL NOT NULL,
  threads         INTEGER NOT NULL
);

CREATE INDEX shapes_by_label ON shapes (label);
