//! Geometry on SE(3): poses and the thesis's pose metric.
