//! VFM firmware for QEMU `netduinoplus2`: the finger logic against a simulated plant, served on USART2.
//!
//! QEMU 7.2 models the STM32F405's USARTs but not its RCC, GPIO or timers in a way a HAL would
//! accept (an embassy build hangs waiting for clocks), so this board talks to bare registers and
//! keeps time with the Cortex-M SysTick, which QEMU does model. Motors, encoder and optical switch
//! are `vfm_logic::SimPlant`, stepped in the same 1 ms ticks the NUCLEO build uses.
#![no_std]
#![no_main]

use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{entry, exception};
use panic_halt as _;
use vfm_logic::{Finger, FingerConfig, FingerServer, PlantConfig, SimPlant};
use vfm_proto::MAX_ENCODED_FRAME_LEN;

/// QEMU clocks the netduinoplus2 core at 168 MHz.
const CORE_CLOCK_HZ: u32 = 168_000_000;

/// Milliseconds since boot, advanced by SysTick.
static MILLIS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    MILLIS.fetch_add(1, Ordering::Relaxed);
}

/// USART2 at its STM32F4 address, driven by polling.
mod usart2 {
    use core::ptr::{read_volatile, write_volatile};

    const BASE: usize = 0x4000_4400;
    const SR: *mut u32 = BASE as *mut u32;
    const DR: *mut u32 = (BASE + 0x04) as *mut u32;
    const BRR: *mut u32 = (BASE + 0x08) as *mut u32;
    const CR1: *mut u32 = (BASE + 0x0C) as *mut u32;
    const SR_RXNE: u32 = 1 << 5;
    const SR_TXE: u32 = 1 << 7;
    const CR1_UE: u32 = 1 << 13;
    const CR1_TE: u32 = 1 << 3;
    const CR1_RE: u32 = 1 << 2;

    /// Enable transmitter and receiver. QEMU drops received bytes unless UE and RE are set.
    pub fn init() {
        // SAFETY: USART2's registers exist at this address on the F405 and nothing else uses them.
        unsafe {
            // 115200 baud from the 42 MHz APB1 clock (QEMU ignores it; a real F405 would not).
            write_volatile(BRR, 42_000_000 / 115_200);
            write_volatile(CR1, CR1_UE | CR1_TE | CR1_RE);
        }
    }

    /// One received byte, if any.
    pub fn try_read() -> Option<u8> {
        // SAFETY: see `init`; reading DR clears RXNE, which is what we want.
        unsafe { (read_volatile(SR) & SR_RXNE != 0).then(|| read_volatile(DR) as u8) }
    }

    /// Send bytes, waiting for the transmit register each time.
    pub fn write(bytes: &[u8]) {
        for &b in bytes {
            // SAFETY: see `init`.
            unsafe {
                while read_volatile(SR) & SR_TXE == 0 {}
                write_volatile(DR, b as u32);
            }
        }
    }
}

#[entry]
fn main() -> ! {
    let mut core = cortex_m::Peripherals::take().expect("taken once at boot");
    core.SYST.set_clock_source(SystClkSource::Core);
    core.SYST.set_reload(CORE_CLOCK_HZ / 1000 - 1);
    core.SYST.clear_current();
    core.SYST.enable_interrupt();
    core.SYST.enable_counter();
    usart2::init();

    let mut server = FingerServer::new(Finger::new(FingerConfig::default(), 0));
    let mut plant = SimPlant::new(PlantConfig::default());
    let mut sim_ms: u32 = 0;
    let mut reply = [0u8; MAX_ENCODED_FRAME_LEN];
    loop {
        // Catch up on every elapsed tick so control runs at a fixed 1 ms step even when a
        // reply kept the loop busy.
        let now_ms = MILLIS.load(Ordering::Relaxed);
        while sim_ms != now_ms {
            sim_ms = sim_ms.wrapping_add(1);
            let outputs = server.step(sim_ms, plant.sensors());
            plant.step(1, &outputs);
        }
        if let Some(byte) = usart2::try_read() {
            if let Some(len) = server.on_byte(byte, sim_ms, &mut reply) {
                usart2::write(&reply[..len]);
            }
        }
    }
}
