//! Running the real binary, shared by the command-line tests (included with
//! `mod common;`).
#![allow(dead_code)]

use std::process::{Command, Output};

/// `waveglint ARGS`, run to completion.
pub fn waveglint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waveglint"))
        .args(args)
        .output()
        .expect("the binary runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
