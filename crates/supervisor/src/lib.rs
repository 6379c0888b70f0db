//! helinav-supervisor: Scenario files and the navigation supervisor that closes the loop through a Plant.
#![warn(missing_docs)]
