// vqgrasp.train: train_rggcnn2's run as a call, its options as keyword arguments (the flags'
// names with underscores), the same run folder, and a progress callback after every epoch that
// can stop the run (train(out, resume=True) continues it, as train_rggcnn2 --resume does).
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <functional>
#include <map>

#include "bindings.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/train/losses.hpp"
#include "vqgrasp/train/report.hpp"
#include "vqgrasp/train/run_folder.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::python {
namespace {
namespace fs = std::filesystem;

// What a run is given besides TrainOptions: where its data is and how it is split.
struct RunSource {
  train::RunData data;
  std::string phase = "both";
};

// One finished epoch as the callback and the result see it.
struct Epoch {
  train::EpochRecord record;
  int epochs = 0;  // of its phase
};

using Setter = std::function<void(const py::handle&, train::TrainOptions&, RunSource&)>;

template <typename T>
T as(const py::handle& value) {
  return value.cast<T>();
}

// The keyword arguments that define a run: train_rggcnn2's flags, dashes as underscores.
const std::map<std::string, Setter>& run_options() {
  using O = train::TrainOptions;
  static const std::map<std::string, Setter> setters = {
      {"model", [](auto& v, O& o, RunSource&) { o.model = as<std::string>(v); }},
      {"options",
       [](auto& v, O& o, RunSource&) {
         o.model_options = py::isinstance<py::str>(v)
                               ? as<std::string>(v)
                               : as<std::string>(py::module_::import("json").attr("dumps")(v));
       }},
      {"labelled_ratio", [](auto& v, O& o, RunSource&) { o.labelled_ratio = as<double>(v); }},
      {"pretrain_epochs", [](auto& v, O& o, RunSource&) { o.pretrain_epochs = as<int>(v); }},
      {"epochs", [](auto& v, O& o, RunSource&) { o.grasp_epochs = as<int>(v); }},
      {"batch", [](auto& v, O& o, RunSource&) { o.batch_size = as<int>(v); }},
      {"batches_per_epoch",
       [](auto& v, O& o, RunSource&) { o.grasp_batches_per_epoch = as<std::size_t>(v); }},
      {"lr", [](auto& v, O& o, RunSource&) { o.grasp_learning_rate = as<double>(v); }},
      {"pretrain_lr", [](auto& v, O& o, RunSource&) { o.pretrain_learning_rate = as<double>(v); }},
      {"match_decoder_scale",
       [](auto& v, O& o, RunSource&) { o.match_decoder_scale = as<bool>(v); }},
      {"lr_schedule",
       [](auto& v, O& o, RunSource&) {
         o.lr_schedule = train::LrSchedule::parse(as<std::string>(v));
       }},
      {"crop", [](auto& v, O& o, RunSource&) { o.sample.crop.crop_size = as<int>(v); }},
      {"size", [](auto& v, O& o, RunSource&) { o.sample.crop.output_size = as<int>(v); }},
      {"input", [](auto& v, O& o,
                   RunSource&) { o.sample.input = data::parse_input_kind(as<std::string>(v)); }},
      {"augment",
       [](auto& v, O& o, RunSource&) {
         o.sample.crop.random_rotate = o.sample.crop.random_zoom = as<bool>(v);
       }},
      {"zoom_min", [](auto& v, O& o, RunSource&) { o.sample.crop.zoom_min = as<double>(v); }},
      {"workers", [](auto& v, O& o, RunSource&) { o.workers = as<int>(v); }},
      {"val_share", [](auto& v, O& o, RunSource&) { o.validation_share = as<double>(v); }},
      {"width_loss",
       [](auto& v, O& o, RunSource&) {
         o.width_loss = train::parse_width_loss(as<std::string>(v));
       }},
      {"patience", [](auto& v, O& o, RunSource&) { o.patience = as<int>(v); }},
      {"seed", [](auto& v, O& o, RunSource&) { o.seed = as<std::uint64_t>(v); }},
      {"precision",
       [](auto& v, O& o, RunSource&) {
         // The precision in effect, as train_rggcnn2 records it: fp32, with its one line, where
         // the CPU has no bf16; the process's own setting is left as it was.
         o.precision = usable_conv_precision(parse_conv_precision(as<std::string>(v)));
       }},
      {"pretrained", [](auto& v, O& o, RunSource&) { o.pretrained = as<fs::path>(v); }},
      {"init", [](auto& v, O& o, RunSource&) { o.init = as<fs::path>(v); }},
      {"phase", [](auto& v, O&, RunSource& s) { s.phase = as<std::string>(v); }},
      {"data", [](auto& v, O&, RunSource& s) { s.data.data = as<fs::path>(v); }},
      {"split", [](auto& v, O&, RunSource& s) { s.data.spec = as<std::string>(v); }},
      {"dataset", [](auto& v, O&, RunSource& s) { s.data.dataset = as<std::string>(v); }},
      {"jacquard_depth",
       [](auto& v, O&, RunSource& s) { s.data.jacquard_depth = as<std::string>(v); }},
  };
  return setters;
}

data::DatasetOptions dataset_options(const train::RunData& source) {
  data::DatasetOptions options;
  if (!source.dataset.empty()) options.kind = data::parse_dataset_kind(source.dataset);
  if (source.jacquard_depth != "perfect" && source.jacquard_depth != "stereo")
    throw ValueError("jacquard_depth: expected perfect or stereo, got \"" + source.jacquard_depth +
                     "\"");
  options.jacquard_depth = source.jacquard_depth == "stereo" ? data::JacquardDepth::kStereo
                                                             : data::JacquardDepth::kPerfect;
  return options;
}

py::dict metrics_of(const train::EpochRecord& r, bool validation) {
  py::dict d;
  for (const auto& [name, value] : r.metrics)
    if ((name.rfind("val_", 0) == 0) == validation) d[py::str(name)] = value;
  return d;
}

struct TrainResult {
  train::TrainingRun run;
  train::TrainOptions options;
  fs::path dir;
  std::string summary;  // run_summary_json
};

}  // namespace

void bind_training(py::module_& m) {
  py::class_<Epoch>(m, "Epoch", R"(One finished training epoch, as the progress callback sees it.)")
      .def_property_readonly(
          "phase", [](const Epoch& e) { return e.record.phase; },
          "'pretrain' (phase 1: the VQ-VAE) or 'grasp' (phase 2).")
      .def_property_readonly(
          "epoch", [](const Epoch& e) { return e.record.epoch; }, "The epoch, from 1.")
      .def_readonly("epochs", &Epoch::epochs, "The phase's epoch count.")
      .def_property_readonly(
          "loss", [](const Epoch& e) { return e.record.mean_loss; },
          "The mean loss over the epoch's batches.")
      .def_property_readonly(
          "losses", [](const Epoch& e) { return metrics_of(e.record, false); },
          "The means of the loss's parts and the phase's figures (phase 1: reconstruction, "
          "quantizer, perplexity, codes_used; phase 2: quality, cos2, sin2, width).")
      .def_property_readonly(
          "validation",
          [](const Epoch& e) -> py::object {
            py::dict d = metrics_of(e.record, true);
            if (d.empty()) return py::none();
            return std::move(d);
          },
          "val_accuracy, val_ci_low and val_ci_high after a validated phase-2 epoch, else None.")
      .def_property_readonly(
          "images", [](const Epoch& e) { return e.record.images; }, "Images trained on.")
      .def_property_readonly(
          "seconds", [](const Epoch& e) { return e.record.seconds; },
          "The epoch's time, validation included.")
      .def("__repr__", [](const Epoch& e) {
        return "<vqgrasp.Epoch " + e.record.phase + " " + std::to_string(e.record.epoch) + "/" +
               std::to_string(e.epochs) + " loss " + std::to_string(e.record.mean_loss) + ">";
      });

  py::class_<TrainResult>(m, "TrainingResult",
                          R"(What a training run did and where its files are.)")
      .def_property_readonly(
          "finished", [](const TrainResult& r) { return r.run.finished; },
          "False when the callback or stop_after stopped it (train(out, resume=True) goes on).")
      .def_property_readonly(
          "history",
          [](const TrainResult& r) {
            std::vector<Epoch> epochs;
            for (const train::EpochRecord& record : r.run.history)
              epochs.push_back({record, record.phase == "pretrain" ? r.options.pretrain_epochs
                                                                   : r.options.grasp_epochs});
            return epochs;
          },
          "Every epoch of the run (a resumed run's earlier ones too), as Epoch objects.")
      .def_property_readonly(
          "best_val_accuracy", [](const TrainResult& r) { return r.run.best_val_accuracy; },
          "The best phase-2 validation accuracy (-1 without validation).")
      .def_readonly("dir", &TrainResult::dir, "The run folder.")
      .def_property_readonly(
          "checkpoint", [](const TrainResult& r) { return r.dir / train::kLastCheckpoint; },
          "last.safetensors: the model after the last epoch (and what resuming reads).")
      .def_property_readonly(
          "best_checkpoint", [](const TrainResult& r) { return r.dir / train::kBestCheckpoint; },
          "best.safetensors: the phase-2 epoch with the best validation accuracy.")
      .def_property_readonly(
          "summary",
          [](const TrainResult& r) { return py::module_::import("json").attr("loads")(r.summary); },
          "train_rggcnn2 --json's object: labelled, unlabelled and validation names, history.")
      .def("__repr__", [](const TrainResult& r) {
        return "<vqgrasp.TrainingResult " + std::to_string(r.run.history.size()) + " epochs, " +
               (r.run.finished ? "finished" : "stopped") + ", in " + r.dir.string() + ">";
      });

  m.def(
      "train",
      [](const fs::path& out, bool resume, const std::optional<py::function>& progress,
         int stop_after, const py::kwargs& kwargs) {
        train::TrainOptions options;
        RunSource source;
        for (const auto& [key, value] : kwargs) {
          const std::string name = key.cast<std::string>();
          const auto setter = run_options().find(name);
          if (setter == run_options().end())
            throw py::type_error("train() got an unexpected keyword argument '" + name + "'");
          if (resume)
            throw ValueError(name +
                             " cannot be given with resume=True: a resumed run keeps the "
                             "options it was started with");
          try {
            setter->second(value, options, source);
          } catch (const py::cast_error&) {
            throw py::type_error("train(): " + name + "=" + py::repr(value).cast<std::string>() +
                                 " has the wrong type");
          }
        }
        if (stop_after < 0) throw ValueError("stop_after: expected 0 (never) or more");
        if (source.phase != "both" && source.phase != "pretrain")
          throw ValueError("phase: expected both or pretrain, got \"" + source.phase + "\"");
        options.pretrain_only = source.phase == "pretrain";
        if (resume) {
          options = train::read_run(out).options;
          source.data = train::run_data_from_json(train::read_run(out).info.split,
                                                  (out / train::kLastCheckpoint).string());
        } else if (!options.init.empty()) {  // as train_rggcnn2 --init: its model and options
          const models::CheckpointInfo info = models::read_checkpoint_info(options.init);
          if (info.model != options.model)
            throw ValueError("init: " + options.init.string() + " holds a '" + info.model +
                             "' model, not the '" + options.model + "' of model");
          if (!kwargs.contains("options")) options.model_options = info.options;
        }
        TrainResult result;
        result.dir = out;
        const auto on_epoch = [&](const train::EpochRecord& record, models::Model&) {
          py::gil_scoped_acquire acquire;
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C, between epochs
          if (!progress) return true;
          const py::object answer = (*progress)(Epoch{
              record, record.phase == "pretrain" ? options.pretrain_epochs : options.grasp_epochs});
          return answer.is_none() || answer.cast<bool>();
        };
        py::gil_scoped_release release;
        if (source.data.data.empty()) source.data.data = data::default_dataset();
        const data::GraspDataset dataset(source.data.data, dataset_options(source.data));
        if (dataset.size() == 0)
          throw FileError(source.data.data.string(),
                          "no " + data::to_string(dataset.kind()) + " samples found");
        if (source.data.spec.empty()) source.data.spec = data::default_split(dataset.kind());
        source.data.dataset = data::to_string(dataset.kind());
        const data::Split parts = data::make_split(dataset, source.data.spec);
        train::RunOutput output;
        output.dir = out;
        output.stop_after_epochs = stop_after;
        output.info.split = train::run_data_json(source.data);
        for (std::size_t i : parts.test) output.info.held_out.push_back(dataset[i].name);
        result.run = resume
                         ? train::resume_two_phase(dataset, parts.train, output, on_epoch)
                         : train::train_two_phase(dataset, parts.train, options, output, on_epoch);
        result.options = options;
        result.summary = train::run_summary_json(result.run, options, dataset,
                                                 out / train::kLastCheckpoint, parts.test.size());
        return result;
      },
      py::arg("out"), py::kw_only(), py::arg("resume") = false, py::arg("progress") = py::none(),
      py::arg("stop_after") = 0,
      R"(Trains a grasp network as train_rggcnn2 does, writing its run folder ``out``.

Keyword options are train_rggcnn2's flags with underscores: model ('rggcnn2', 'rggcnn',
'ggcnn2', 'ggcnn', 'grconvnet3'), options (model options, a dict or JSON text), data (a Cornell
or Jacquard folder; default: the built-in synthetic set), split, dataset, jacquard_depth,
labelled_ratio, phase ('both' or 'pretrain'), pretrained, init, pretrain_epochs, epochs, batch,
batches_per_epoch, lr, pretrain_lr, lr_schedule, match_decoder_scale, crop, size, input,
augment, zoom_min, workers, val_share, width_loss, patience, seed.

``progress(epoch)`` is called after every epoch (once its files are written) with an Epoch;
returning False stops the run there (``stop_after=N`` stops after N epochs in all), and
``train(out, resume=True)`` continues it to the weights an uninterrupted run ends with. An
exception raised by the callback ends the run with that exception (its folder resumable).
Returns a TrainingResult.)");
}

}  // namespace vqgrasp::python
