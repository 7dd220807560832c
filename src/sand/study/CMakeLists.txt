sand_add_stage(study sand::collision)
