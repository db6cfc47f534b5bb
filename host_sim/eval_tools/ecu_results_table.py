#!/usr/bin/env python3
"""The README's results table: the ECU's rows of mu_eval's results.csv, one line per car, scenario and
road mode, with the figures the estimator issue sets targets on and mu_eval's verdict on them.

usage: ecu_results_table.py RESULTS.csv --cars CAR [CAR ...]

run_demo.sh names each row's scenario with the car after it (none for the default C-class), so the
cars of the run are needed to split the names again. Valid % is of the whole log; RMSE, coverage and
false Valid are over the Valid time; "misses" are mu_eval's targets column where it is not "met".
"""
import argparse
import csv
import math

DEFAULT_CAR = "c_class"  # run_demo.sh leaves the default car out of the file names
ROAD_MODES = ["consistent", "lmu_scaled", "kiencke"]  # mu_eval's order
HEADER = ("| car | scenario | road mode | Valid % | RMSE | coverage % | false Valid % | t±0.05 exc [s] | misses |\n"
          "|---|---|---|---:|---:|---:|---:|---:|---|")


def number(text, scale, decimals):
    """mu_eval's CSV cell as the table shows it: a dash for no value."""
    try:
        value = float(text)
    except ValueError:
        return "–"
    return "–" if math.isnan(value) else f"{scale * value:.{decimals}f}"


def split_car(scenario, cars):
    for car in cars:
        if car != DEFAULT_CAR and scenario.endswith("_" + car):
            return car, scenario[: -len(car) - 1]
    return DEFAULT_CAR, scenario


def sort_key(row, cars):
    """By car in the run's order, then road mode, then scenario."""
    car, scenario = split_car(row["scenario"], cars)
    return cars.index(car) if car in cars else len(cars), ROAD_MODES.index(row["road_mode"]), scenario


def table_line(row, cars):
    car, scenario = split_car(row["scenario"], cars)
    t05 = row["t05_excitation_s"]
    misses = row["targets"].strip()
    return (f"| {car} | {scenario} | {row['road_mode']} | {number(row['availability'], 100, 1)} | "
            f"{number(row['rmse'], 1, 3)} | {number(row['coverage'], 100, 1)} | "
            f"{number(row['false_valid'], 100, 1)} | {t05 if t05 in ('never', 'n/a') else number(t05, 1, 2)} | "
            f"{'' if misses == 'met' else '**' + misses + '**'} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="results.csv written by mu_eval")
    parser.add_argument("--cars", nargs="+", default=[DEFAULT_CAR], help="the cars of the run")
    args = parser.parse_args()
    with open(args.results, newline="") as file:
        rows = [row for row in csv.DictReader(file) if row["estimator"] == "ecu"]
    rows.sort(key=lambda row: sort_key(row, args.cars))
    print(HEADER)
    for row in rows:
        print(table_line(row, args.cars))


if __name__ == "__main__":
    main()
