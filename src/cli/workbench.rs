pub fn run(_m: Option<&std::path::Path>, _ascii: bool) -> Result<(), String> {
    Err("workbench: not built yet".into())
}
