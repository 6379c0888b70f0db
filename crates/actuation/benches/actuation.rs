//! Criterion benchmarks: actuation matrix, field, gradient, allocation, and one rotating-field
//! control cycle (eq. 23 + allocation), and the coil-bank step of the twin.

use criterion::{Criterion, criterion_group, criterion_main};
use helinav_actuation::{
    ActuationParams, CoilBank, CoilSystem, allocate_field_and_force, rotating_field,
};
use nalgebra::Vector3;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let params = ActuationParams::default();
    let sys = CoilSystem::new(&params).expect("default system");
    let p = Vector3::new(4e-4, -3e-4, 0.0);
    let b = Vector3::new(6.0, -3.0, 7.0);
    let currents = sys.allocate(&p, &b).expect("allocation").currents_a;

    c.bench_function("actuation_matrix", |bch| {
        bch.iter(|| sys.actuation_matrix(black_box(&p)))
    });
    c.bench_function("field", |bch| {
        bch.iter(|| sys.field(black_box(&p), black_box(&currents)))
    });
    c.bench_function("field_gradient", |bch| {
        bch.iter(|| sys.field_gradient(black_box(&p), black_box(&currents)))
    });
    c.bench_function("allocate", |bch| {
        bch.iter(|| sys.allocate(black_box(&p), black_box(&b)))
    });
    c.bench_function("rotating_field+allocate+field", |bch| {
        let mut phase = 0.0;
        bch.iter(|| {
            phase += 0.01;
            let bd = rotating_field(black_box(0.7), 0.0, phase, params.field_mt);
            let a = sys.allocate(&p, &bd).expect("allocation");
            sys.field(&p, &a.currents_a)
        })
    });
    c.bench_function("allocate_field_and_zero_force", |bch| {
        let m = b.normalize() * 1.3e-12;
        let f = Vector3::zeros();
        let en = sys.enabled();
        bch.iter(|| allocate_field_and_force(&sys, black_box(&p), black_box(&b), &f, &m, &en))
    });
    c.bench_function("coil_bank_step_1ms", |bch| {
        let mut bank = CoilBank::new(&params).expect("bank");
        bch.iter(|| bank.step(black_box(&currents), 1e-3))
    });
}

criterion_group!(actuation, benches);
criterion_main!(actuation);
