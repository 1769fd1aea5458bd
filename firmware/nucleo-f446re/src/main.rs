//! VFM firmware for the NUCLEO-F446RE: the finger logic on real motors, encoder and optical switch.
//!
//! Pin map (see firmware/README.md for wiring): USART2 PA2/PA3 on the ST-LINK virtual COM port,
//! TIM1 CH1/CH2 (PA8 = D7, PA9 = D8) as the PWM inputs of a TB6612FNG dual H-bridge for the
//! steering motor and the ERM, PB5/PB4 (D4/D5) and PB10/PA10 (D6/D2) as their direction inputs,
//! PC7 (D9) as the bridge's standby, TIM3 (PA6 = D12, PA7 = D11) as the quadrature encoder,
//! PB0 (A3) as the optical switch and PA5 (LD2) as a status LED. The IWDG resets a hung loop.
#![no_std]
#![no_main]

use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{entry, exception};
use embedded_hal::digital::OutputPin;
use panic_halt as _;
use stm32f4xx_hal::{
    pac, prelude::*, qei::Qei, rcc::Config, serial::config::Config as SerialConfig,
    watchdog::IndependentWatchdog,
};
use vfm_logic::{BridgeDirection, Finger, FingerConfig, FingerServer, SensorInputs};
use vfm_proto::MAX_ENCODED_FRAME_LEN;

/// The ERM is rated 3 V but shares the bridge's 5 V motor supply: `FingerConfig`'s full duty
/// means rated voltage, so the PWM is scaled down to keep its mean voltage within rating.
const ERM_DUTY_SCALE: f32 = 3.0 / 5.0;
/// A slotted optical switch with a pulled-up phototransistor reads high when the flag blocks it.
const SWITCH_BLOCKED_IS_HIGH: bool = true;
/// 20 kHz: above hearing, and slow enough for the TB6612FNG's switching times.
const PWM_HZ: u32 = 20_000;
/// The IWDG resets the chip if the main loop stalls this long; the finger then homes again.
const HARDWARE_WATCHDOG_MS: u32 = 100;

/// Milliseconds since boot, advanced by SysTick.
static MILLIS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    MILLIS.fetch_add(1, Ordering::Relaxed);
}

/// H-bridge input levels and PWM compare value for a signed duty.
///
/// TB6612FNG: IN1/IN2 = H/L forward, L/H reverse, L/L stop (outputs off, the motor coasts).
fn bridge(duty: f32, max_compare: u16) -> (bool, bool, u16) {
    let compare = (duty.abs().clamp(0.0, 1.0) * max_compare as f32) as u16;
    if compare == 0 {
        (false, false, 0)
    } else if duty > 0.0 {
        (true, false, compare)
    } else {
        (false, true, compare)
    }
}

fn set<P: OutputPin>(pin: &mut P, high: bool) {
    // GPIO writes on this chip cannot fail (the error type is Infallible).
    let _ = if high { pin.set_high() } else { pin.set_low() };
}

#[entry]
fn main() -> ! {
    let dp = pac::Peripherals::take().expect("taken once at boot");
    let mut cp = cortex_m::Peripherals::take().expect("taken once at boot");
    // The ST-LINK feeds an 8 MHz clock into OSC_IN (HSE bypass); 84 MHz is plenty for a 1 kHz loop.
    let mut rcc = dp.RCC.freeze(
        Config::hse(8.MHz())
            .bypass_hse_oscillator()
            .sysclk(84.MHz()),
    );
    let gpioa = dp.GPIOA.split(&mut rcc);
    let gpiob = dp.GPIOB.split(&mut rcc);
    let gpioc = dp.GPIOC.split(&mut rcc);

    // Bridge in standby before anything else can move a motor.
    let mut bridge_standby = gpioc.pc7.into_push_pull_output();
    bridge_standby.set_low();
    let mut steer_in1 = gpiob.pb5.into_push_pull_output();
    let mut steer_in2 = gpiob.pb4.into_push_pull_output();
    let mut erm_in1 = gpiob.pb10.into_push_pull_output();
    let mut erm_in2 = gpioa.pa10.into_push_pull_output();
    let mut led = gpioa.pa5.into_push_pull_output();

    let (_pwm, (steer_channel, erm_channel, ..)) = dp.TIM1.pwm_hz(PWM_HZ.Hz(), &mut rcc);
    let mut steer_pwm = steer_channel.with(gpioa.pa8);
    let mut erm_pwm = erm_channel.with(gpioa.pa9);
    let max_compare = steer_pwm.get_max_duty();
    steer_pwm.set_duty(0);
    erm_pwm.set_duty(0);
    steer_pwm.enable();
    erm_pwm.enable();

    let encoder = Qei::new(dp.TIM3, (gpioa.pa6, gpioa.pa7), &mut rcc);
    let optical_switch = gpiob.pb0.into_pull_up_input();

    let serial = dp
        .USART2
        .serial::<u8>(
            (gpioa.pa2, gpioa.pa3),
            SerialConfig::default().baudrate(115_200.bps()),
            &mut rcc,
        )
        .expect("115200 8N1 is reachable from 42 MHz APB1");
    let (mut tx, mut rx) = serial.split();

    let mut watchdog = IndependentWatchdog::new(dp.IWDG);
    watchdog.start(HARDWARE_WATCHDOG_MS.millis());

    cp.SYST.set_clock_source(SystClkSource::Core);
    cp.SYST.set_reload(rcc.clocks.sysclk().raw() / 1000 - 1);
    cp.SYST.clear_current();
    cp.SYST.enable_interrupt();
    cp.SYST.enable_counter();

    let mut server = FingerServer::new(Finger::new(FingerConfig::default(), 0));
    let mut tick_ms: u32 = 0;
    let mut reply = [0u8; MAX_ENCODED_FRAME_LEN];
    bridge_standby.set_high();
    loop {
        // Fed only when the control loop ticked since the last pass: a stalled SysTick, not only
        // a hung main loop, lets the IWDG reset the chip.
        if server.finger_mut().control_ticked_since_last_check() {
            watchdog.feed();
        }
        // One control step per elapsed millisecond, so the loop's period stays fixed even when a
        // reply kept it busy for a few ms.
        let now_ms = MILLIS.load(Ordering::Relaxed);
        while tick_ms != now_ms {
            tick_ms = tick_ms.wrapping_add(1);
            let sensors = SensorInputs {
                encoder_raw: encoder.count(),
                optical_switch_blocked: optical_switch.is_high() == SWITCH_BLOCKED_IS_HIGH,
            };
            let outputs = server.step(tick_ms, sensors);

            let (in1, in2, compare) = bridge(outputs.steering_duty, max_compare);
            set(&mut steer_in1, in1);
            set(&mut steer_in2, in2);
            steer_pwm.set_duty(compare);

            let erm_signed = match outputs.erm.direction {
                BridgeDirection::Forward => outputs.erm.duty,
                BridgeDirection::Reverse => -outputs.erm.duty,
                BridgeDirection::Coast => 0.0,
            };
            let (in1, in2, compare) = bridge(erm_signed * ERM_DUTY_SCALE, max_compare);
            set(&mut erm_in1, in1);
            set(&mut erm_in2, in2);
            erm_pwm.set_duty(compare);

            // LD2: steady once homed, blinking at 2 Hz while not.
            let homed = server.finger().homing_state() == vfm_proto::HomingState::Homed;
            set(&mut led, homed || (tick_ms / 250) & 1 == 0);
        }
        // Errors (overrun, framing) lose a byte; the CRC and the host's retry handle that.
        if let Ok(byte) = embedded_hal_nb::serial::Read::read(&mut rx) {
            if let Some(len) = server.on_byte(byte, tick_ms, &mut reply) {
                for &b in &reply[..len] {
                    let _ = nb::block!(embedded_hal_nb::serial::Write::write(&mut tx, b));
                }
            }
        }
    }
}
