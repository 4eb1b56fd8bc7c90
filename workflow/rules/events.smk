# Acoustic-emission events from each run's bond breaks (failcast.events), and per rock
# the crack map, the b-value and event rate, and the magnitude-frequency distribution.


rule events:
    input:
        unpack(event_inputs),
    output:
        events="results/{design}/runs/{run}/events.parquet",
        intervals="results/{design}/runs/{run}/event_intervals.parquet",
    log:
        "logs/events/{design}/{run}.log",
    priority: longest_first
    params:
        events=event_settings(),
        youngs_modulus=run_laboratory_modulus,
    script:
        "../scripts/events.py"


rule crack_map_figure:
    input:
        breaks=first_training_run(rules.simulate.output.breaks),
        summary=first_training_run(rules.simulate.output.summary),
    output:
        figure=report(
            "results/{design}/figures/crack_map_{rock}.png",
            caption="../report/crack_map.rst",
            category="Acoustic emission ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/crack_map_{rock}.log",
    script:
        "../scripts/crack_map_figure.py"


rule seismicity_figure:
    input:
        intervals=rock_training_outputs(rules.events.output.intervals),
        tables=rock_training_outputs(rules.simulate.output.table),
    output:
        figure=report(
            "results/{design}/figures/seismicity_{rock}.png",
            caption="../report/seismicity.rst",
            category="Acoustic emission ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/seismicity_{rock}.log",
    script:
        "../scripts/seismicity_figure.py"


rule magnitude_figure:
    input:
        events=rock_training_outputs(rules.events.output.events),
    output:
        figure=report(
            "results/{design}/figures/magnitudes_{rock}.png",
            caption="../report/magnitudes.rst",
            category="Acoustic emission ({design} design)",
            subcategory="{rock}",
        ),
    log:
        "logs/figures/{design}/magnitudes_{rock}.log",
    params:
        min_events=config["events"]["min_events"],
    script:
        "../scripts/magnitude_figure.py"
