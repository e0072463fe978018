//! Plots of swims (shared with `eel optimize`).
