#!/usr/bin/env python3
"""A short GGCNN2 training run on the built-in synthetic data (or --data), with a progress bar
drawn from vqgrasp.train's callback, then the best checkpoint scored on the held-out images.

    python3 train_small.py [--out runs/small] [--epochs 3] [--data FOLDER]
"""

import argparse
import sys

import vqgrasp


def progress_bar(total):
    """A callback that redraws one bar line per epoch; returns True to go on."""
    done = [0]

    def show(epoch):
        done[0] += 1
        filled = round(30 * done[0] / total)
        validation = epoch.validation or {}
        accuracy = f" val {100 * validation['val_accuracy']:.0f}%" if validation else ""
        sys.stdout.write(f"\r[{'#' * filled}{'.' * (30 - filled)}] {epoch.phase} "
                         f"{epoch.epoch}/{epoch.epochs} loss {epoch.loss:.4f}{accuracy}")
        sys.stdout.flush()
        if done[0] == total:
            sys.stdout.write("\n")
        return True

    return show


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="runs/small", help="the run folder")
    parser.add_argument("--epochs", type=int, default=3)
    parser.add_argument("--data", help="a Cornell folder (default: the built-in synthetic set)")
    args = parser.parse_args()

    options = dict(model="ggcnn2", epochs=args.epochs, batch=4, batches_per_epoch=4, crop=240,
                   size=64, val_share=0.2, workers=1)
    if args.data:
        options["data"] = args.data
    result = vqgrasp.train(args.out, progress=progress_bar(args.epochs), **options)
    model = vqgrasp.load(result.best_checkpoint)
    dataset = vqgrasp.CornellDataset(args.data)
    print(f"best validation accuracy {100 * result.best_val_accuracy:.0f}%; held-out images: "
          f"{vqgrasp.evaluate(model, dataset, 'held_out')}")


if __name__ == "__main__":
    main()
