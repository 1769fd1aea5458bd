//! Millisecond tick arithmetic that survives the u32 wrap.

/// Milliseconds from `since` to `now` on a wrapping u32 millisecond clock.
///
/// Negative when `since` is later than `now` (e.g. a frame stamped after the control tick that
/// reads it); a plain `wrapping_sub` would turn that into ~49 days and trip every timeout at once.
pub fn elapsed_ms(now_ms: u32, since_ms: u32) -> i32 {
    now_ms.wrapping_sub(since_ms) as i32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elapsed_across_the_wrap_and_backwards() {
        assert_eq!(elapsed_ms(5, u32::MAX - 4), 10);
        assert_eq!(elapsed_ms(100, 101), -1);
        assert_eq!(elapsed_ms(600, 100), 500);
    }
}
