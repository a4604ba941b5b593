//! One trajectory from an entry state to a terminal event (in progress).
