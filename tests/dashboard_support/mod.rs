//! Support for the dashboard's browser tests.
#![allow(dead_code)]

pub mod webdriver;
