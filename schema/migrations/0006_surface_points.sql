-- isopart schema version 6: each shape's surface as a few hundred points with normals
-- (engine/surface_points.hpp), by which a query checks whether a scan fits a stored shape
-- rigidly up to scale (engine/rigid_fit.hpp). In shape_samples from now on:
--   surface_points  P positions then P normals, float32 x, y, z each (24 P bytes); NULL in
--                   a record written before this version, which `isopart index` describes
--                   again (descriptor algorithm 6)

ALTER TABLE shape_samples ADD COLUMN surface_points BLOB;
