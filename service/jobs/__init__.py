"""Jobs: long operations persisted in a store, run by an executor, cancellable."""
