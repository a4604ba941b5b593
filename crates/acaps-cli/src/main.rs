//! `acaps`: the command-line front end (in progress).
fn main() {}
