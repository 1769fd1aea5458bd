//! The host driver against the virtual finger through a relay that damages one frame in seven in
//! both directions and replays old host frames: every operation either happens exactly once or is
//! reported failed without having happened, and the finger's state is always the one the host was
//! told.

mod common;

use std::time::Duration;

use vfm_link::virtual_finger::{self, VirtualFingerConfig};

#[test]
fn a_damaging_relay_leaves_no_wrong_state_and_no_unreported_execution() {
    let mut finger = virtual_finger::spawn(VirtualFingerConfig::default()).unwrap();
    // a pty round trip takes 1-2 ms: a short wait keeps the 3000 operations quick
    let outcome = common::run_through_a_damaging_relay(
        finger.take_port().unwrap(),
        Duration::from_millis(20),
        3000,
    );
    let summary = &outcome.summary;
    eprintln!("{summary}");
    assert!(
        outcome.up_damaged > 200 && outcome.down_damaged > 200,
        "too little damage: {summary}"
    );
    assert_eq!(outcome.wrong_states, 0, "wrong states: {summary}");
    assert_eq!(
        outcome.failed_but_executed, 0,
        "reported failed but executed: {summary}"
    );
}
