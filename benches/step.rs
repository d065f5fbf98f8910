//! Criterion bench of one full time step at the default state point from its random start.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use swirl::config::Config;
use swirl::init::random_positions;
use swirl::state::{Disks, World};
use swirl::step::Stepper;

fn default_step(c: &mut Criterion) {
    let config = Config::default();
    let disks = Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0);
    let mut world = World::new(&config, disks);
    let mut stepper = Stepper::new(&config);
    stepper.prepare(&mut world);
    let mut group = c.benchmark_group("default state point, random start");
    group.throughput(Throughput::Elements(config.system.disks as u64));
    group.bench_function("full step", |b| b.iter(|| stepper.step(&mut world)));
    group.finish();
}

criterion_group!(benches, default_step);
criterion_main!(benches);
