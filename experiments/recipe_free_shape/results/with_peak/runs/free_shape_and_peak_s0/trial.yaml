configuration: free_shape_and_peak
seed: 0
