configuration: free_shape
seed: 0
