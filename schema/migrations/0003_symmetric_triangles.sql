-- isopart schema version 3: a geodesic matrix is symmetric with a zero diagonal, so both
-- the extremity block and the full matrix keep only their strict lower triangle, row by
-- row (layout in schema/blob_codec.hpp); and a file_vertex_ids BLOB equal to vertex_ids
-- is stored empty (the mesh numbering was kept). The CHECK on the extremity block
-- changes, so both tables are rebuilt: children first, so that no cascade runs.
-- isopart_lower_triangle(matrix, n) is the store's SQL function converting an n x n
-- row-major float32 BLOB.

CREATE TABLE shapes_v3 (
  shape_id            INTEGER PRIMARY KEY,
  name                TEXT NOT NULL UNIQUE,
  label               TEXT,              -- class label; NULL when none was given
  source_path         TEXT NOT NULL,     -- absolute path of the file that was indexed
  content_hash        TEXT NOT NULL,     -- 'fnv1a64:' + 16 hex digits over the file bytes
  file_size           INTEGER NOT NULL,  -- bytes of that file
  vertex_count        INTEGER NOT NULL,  -- of the cleaned mesh (largest component)
  face_count          INTEGER NOT NULL,
  area                NOT NULL,          -- float64
  max_geodesic        NOT NULL,          -- float64: largest geodesic distance seen while sampling
  bbox_min_x          NOT NULL,          -- float64
  bbox_min_y          NOT NULL,          -- float64
  bbox_min_z          NOT NULL,          -- float64
  bbox_max_x          NOT NULL,          -- float64
  bbox_max_y          NOT NULL,          -- float64
  bbox_max_z          NOT NULL,          -- float64
  -- What produced the record: DescriptorParams and the descriptor algorithm version.
  geodesic_backend    TEXT NOT NULL,     -- 'heat' | 'dijkstra'
  base_vertices       INTEGER NOT NULL,
  max_samples         INTEGER NOT NULL,
  dense_radius_factor NOT NULL,          -- float64
  sampling_margin     NOT NULL,          -- float64
  algorithm_version   INTEGER NOT NULL,
  sample_count        INTEGER NOT NULL,  -- U, length of the farthest-point sequence
  extremity_count     INTEGER NOT NULL,  -- E = min(U, 16)
  -- E (E - 1) / 2 float32: the strict lower triangle of the top-left E x E block of the
  -- geodesic matrix.
  extremity_geodesics BLOB NOT NULL
    CHECK (length(extremity_geodesics) = 2 * extremity_count * (extremity_count - 1)),
  indexed_at          TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  CHECK (extremity_count <= sample_count)
);

CREATE TABLE shape_samples_v3 (
  shape_id        INTEGER PRIMARY KEY REFERENCES shapes_v3 (shape_id) ON DELETE CASCADE,
  vertex_ids      BLOB NOT NULL,  -- U int32: internal (cleaned-mesh) vertex ids
  file_vertex_ids BLOB NOT NULL,  -- U int32: vertex numbers in the source file; empty
                                  -- when equal to vertex_ids
  insertion_radii BLOB NOT NULL,  -- U float64
  positions       BLOB NOT NULL,  -- U x 3 float64 (x, y, z per sample)
  normals         BLOB NOT NULL,  -- U x 3 float64 (unit vertex normals)
  geodesics       BLOB NOT NULL   -- U (U - 1) / 2 float32, strict lower triangle; last
);

INSERT INTO shapes_v3
SELECT shape_id, name, label, source_path, content_hash, file_size, vertex_count, face_count,
       area, max_geodesic, bbox_min_x, bbox_min_y, bbox_min_z, bbox_max_x, bbox_max_y,
       bbox_max_z, geodesic_backend, base_vertices, max_samples, dense_radius_factor,
       sampling_margin, algorithm_version, sample_count, extremity_count,
       isopart_lower_triangle(extremity_geodesics, extremity_count), indexed_at
FROM shapes;

INSERT INTO shape_samples_v3
SELECT p.shape_id, p.vertex_ids,
       CASE WHEN p.file_vertex_ids = p.vertex_ids THEN x'' ELSE p.file_vertex_ids END,
       p.insertion_radii, p.positions, p.normals,
       isopart_lower_triangle(p.geodesics, s.sample_count)
FROM shape_samples p JOIN shapes s USING (shape_id);

DROP TABLE shape_samples;
DROP TABLE shapes;
ALTER TABLE shapes_v3 RENAME TO shapes;
ALTER TABLE shape_samples_v3 RENAME TO shape_samples;
CREATE INDEX shapes_by_label ON shapes (label);
