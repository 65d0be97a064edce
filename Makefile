.PHONY: help fmt lint test bench walk ci

help:  ## list the targets
	@grep -E '^[a-z]+:.*##' $(MAKEFILE_LIST) | sed 's/:.*## /\t/'

fmt:  ## format Rust code
	cargo fmt --all

lint:  ## rustfmt check and clippy (needs a Python for gait-py)
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings

test:  ## every test (Rust and Python), as CI runs it
	bash scripts/test.sh

bench:  ## criterion benches
	cargo bench --bench dynamics --bench simulate --bench hu

walk:  ## the main job on the default scenario
	cargo run --release --example standing

ci:  ## what CI runs
	bash .ci/run
