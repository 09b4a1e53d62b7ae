vrw_add_model(cell GOLDEN vrw_vfray)
