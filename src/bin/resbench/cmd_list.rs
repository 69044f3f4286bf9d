use resbench::reservoir::REGISTRY;

pub fn main() -> resbench::Result<()> {
    for spec in REGISTRY {
        outln!("{:<10} {}", spec.name, spec.about);
    }
    Ok(())
}
