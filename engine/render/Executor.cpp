// The graph executor (in progress).
