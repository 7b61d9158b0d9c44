// ploughsim report: draws the embedded plotly figures, switches the time-history plots
// between time and distance, and runs the 3-D replay. No network: everything it reads
// is in <script type="application/json"> elements of this page.
"use strict";

(function () {
  function readJson(id) {
    var element = document.getElementById(id);
    return element ? JSON.parse(element.textContent) : null;
  }

  var config = readJson("plot-config");
  var drawn = [];
  document.querySelectorAll("script.plot-figure").forEach(function (element) {
    var figure = JSON.parse(element.textContent);
    var target = document.getElementById(element.dataset.target);
    drawn.push(Plotly.newPlot(target, figure.data, figure.layout, config));
  });

  // --- time / distance switch ------------------------------------------------------
  var axes = [];
  document.querySelectorAll("script.plot-axes").forEach(function (element) {
    axes.push({ target: document.getElementById(element.dataset.target), axes: JSON.parse(element.textContent) });
  });

  function setHorizontalAxis(kind) {
    var updates = axes.map(function (entry) {
      var axis = entry.axes[kind];
      if (!axis) {
        return Promise.resolve();
      }
      var count = entry.target.data.length;
      var xs = [];
      for (var index = 0; index < count; index += 1) {
        xs.push(axis.values);
      }
      var layout = {};
      entry.axes.names.forEach(function (name) {
        layout[name + ".autorange"] = true;
      });
      layout[entry.axes.bottom + ".title.text"] = axis.label;
      return Plotly.restyle(entry.target, { x: xs }).then(function () {
        return Plotly.relayout(entry.target, layout);
      });
    });
    return Promise.all(updates).then(function () {
      document.body.dataset.horizontalAxis = kind;
    });
  }

  document.querySelectorAll("input[name=horizontal-axis]").forEach(function (radio) {
    radio.addEventListener("change", function () {
      if (radio.checked) {
        setHorizontalAxis(radio.value);
      }
    });
  });

  // --- replay ----------------------------------------------------------------------
  function hexToRgb(hex) {
    return [1, 3, 5].map(function (start) {
      return parseInt(hex.slice(start, start + 2), 16);
    });
  }

  function forceColour(colours, fraction) {
    var scaled = Math.min(Math.max(fraction, 0), 1) * (colours.length - 1);
    var index = Math.min(Math.floor(scaled), colours.length - 2);
    var local = scaled - index;
    var low = hexToRgb(colours[index]);
    var high = hexToRgb(colours[index + 1]);
    var rgb = low.map(function (value, k) {
      return Math.round(value + (high[k] - value) * local);
    });
    return "rgb(" + rgb.join(",") + ")";
  }

  // World coordinates of body-frame vertices [x0, y0, z0, x1, ...] for a pose
  // [px, py, pz, r00, r01, r02, r10, r11, r12, r20, r21, r22] (row-major rotation).
  function place(vertices, pose) {
    var count = vertices.length / 3;
    var x = new Array(count);
    var y = new Array(count);
    var z = new Array(count);
    for (var n = 0; n < count; n += 1) {
      var a = vertices[3 * n];
      var b = vertices[3 * n + 1];
      var c = vertices[3 * n + 2];
      x[n] = pose[0] + pose[3] * a + pose[4] * b + pose[5] * c;
      y[n] = pose[1] + pose[6] * a + pose[7] * b + pose[8] * c;
      z[n] = pose[2] + pose[9] * a + pose[10] * b + pose[11] * c;
    }
    return [x, y, z];
  }

  function columns(points) {
    return [0, 1, 2].map(function (k) {
      return points.map(function (point) {
        return point[k];
      });
    });
  }

  function lastAtOrBefore(values, limit) {
    var low = 0;
    var high = values.length - 1;
    if (values[0] > limit) {
      return 0;
    }
    while (low < high) {
      var middle = Math.ceil((low + high) / 2);
      if (values[middle] <= limit) {
        low = middle;
      } else {
        high = middle - 1;
      }
    }
    return low;
  }

  // A page's seabed: columns are stations x, rows offsets across the share's path
  // (y = centre + offset); behind the tip the cut (trench and heaps) is added to z.
  function seabedSurface(page, tipX, withGrid) {
    var z = page.z.map(function (row, k) {
      return row.map(function (height, j) {
        return page.x[j] < tipX ? height + 1e-3 * page.cut_mm[k][j] : height;
      });
    });
    var update = { z: [z] };
    if (withGrid) {
      update.x = [page.offsets.map(function () {
        return page.x.slice();
      })];
      update.y = [page.offsets.map(function (offset) {
        return page.centre.map(function (centre) {
          return centre + offset;
        });
      })];
    }
    return update;
  }

  function setUpReplay() {
    var replay = readJson("replay-data");
    if (!replay) {
      return;
    }
    var scene = document.getElementById("replay-plot");
    var gauge = document.getElementById("replay-gauge");
    var slider = document.getElementById("replay-slider");
    var button = document.getElementById("replay-play");
    var label = document.getElementById("replay-label");
    var frames = replay.time.length;
    var shownPage = 0;
    var busy = false;
    var waiting = null;
    var timer = null;

    function draw(frame) {
      var traces = [];
      var x = [];
      var y = [];
      var z = [];
      replay.parts.forEach(function (part) {
        var world = place(part.vertices, replay.poses[part.body][frame]);
        traces.push(part.trace);
        x.push(world[0]);
        y.push(world[1]);
        z.push(world[2]);
      });
      var colours = {};
      replay.lines.forEach(function (line) {
        var world = columns(line.points[frame]);
        traces.push(line.trace);
        x.push(world[0]);
        y.push(world[1]);
        z.push(world[2]);
        if (line.force_colour) {
          colours[line.trace] = forceColour(replay.force_colours, replay.tow_force[frame] / replay.force_top);
        }
      });
      var trench = replay.trench;
      var end = lastAtOrBefore(trench.x, replay.tip_x[frame]) + 1;
      traces.push(trench.trace);
      x.push(trench.x.slice(0, end));
      y.push(trench.y.slice(0, end));
      z.push(trench.z.slice(0, end));

      var steps = [function () {
        return Plotly.restyle(scene, { x: x, y: y, z: z }, traces);
      }];
      Object.keys(colours).forEach(function (trace) {
        steps.push(function () {
          return Plotly.restyle(scene, { "line.color": colours[trace] }, [Number(trace)]);
        });
      });
      var page = replay.frame_page[frame];
      var bounds = replay.pages[page];
      // The seabed of the page, cut into the trench and its heaps behind the share tip.
      var surface = seabedSurface(bounds, replay.tip_x[frame], page !== shownPage);
      steps.push(function () {
        return Plotly.restyle(scene, surface, [replay.surface_trace]);
      });
      if (page !== shownPage) {
        steps.push(function () {
          return Plotly.relayout(scene, {
            "scene.yaxis.range": bounds.ranges.y,
            "scene.zaxis.range": bounds.ranges.z,
            "scene.aspectratio": bounds.aspect
          });
        });
        shownPage = page;
      }
      // The camera follows the plough: the view along x starts a margin behind it
      // and is long enough to hold the vessel (the seabed of the page extends past it).
      if (replay.view) {
        var start = replay.view.start[frame];
        steps.push(function () {
          return Plotly.relayout(scene, { "scene.xaxis.range": [start, start + replay.view.length] });
        });
      }
      steps.push(function () {
        return Plotly.restyle(gauge, { value: [replay.tow_force[frame]] });
      });
      label.textContent = "t = " + replay.time[frame].toFixed(2) + " s, distance " +
        replay.distance[frame].toFixed(2) + " m, tow force " + replay.tow_force[frame].toPrecision(4) + " kN";
      return steps.reduce(function (chain, step) {
        return chain.then(step);
      }, Promise.resolve()).then(function () {
        scene.dataset.frame = String(frame);
      });
    }

    // One update at a time: a slider dragged fast only draws the last frame asked for.
    function show(frame) {
      if (busy) {
        waiting = frame;
        return;
      }
      busy = true;
      draw(frame).then(function () {
        busy = false;
        if (waiting !== null) {
          var next = waiting;
          waiting = null;
          show(next);
        }
      }, function (error) {
        busy = false;
        console.error(error);
      });
    }

    function stop() {
      if (timer !== null) {
        clearInterval(timer);
        timer = null;
      }
      button.textContent = "Play";
    }

    slider.max = String(frames - 1);
    slider.addEventListener("input", function () {
      show(Number(slider.value));
    });
    button.addEventListener("click", function () {
      if (timer !== null) {
        stop();
        return;
      }
      if (Number(slider.value) >= frames - 1) {
        slider.value = "0";
      }
      button.textContent = "Pause";
      timer = setInterval(function () {
        var next = Number(slider.value) + 1;
        if (next >= frames) {
          stop();
          return;
        }
        slider.value = String(next);
        show(next);
      }, 120);
    });
    show(0);
  }

  Promise.all(drawn).then(function () {
    setUpReplay();
    document.body.dataset.plotsReady = "true";
  }, function (error) {
    console.error(error);
  });
})();
