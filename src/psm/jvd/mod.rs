//! The Joint Voronoi Diagram (to be written).
