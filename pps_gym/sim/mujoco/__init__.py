"""The MuJoCo engine of the work cell: the model built in code (:mod:`.model`) and the cell (:mod:`.cell`)."""
