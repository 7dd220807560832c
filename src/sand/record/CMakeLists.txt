# The collision record as a value type, its one serializer and its one reader: what collide
# writes and the analysis reads, so it needs only core (the analysis links no engine).
sand_add_stage(record sand::core)
