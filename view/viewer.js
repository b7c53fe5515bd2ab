// The isopart result page: the scan (left) beside the selected hit (right), each in its own
// WebGL canvas with orbit controls that turn both views alike; colours carry the hit's
// position field to every scan vertex through the per-vertex map; numbered markers are the
// sparse pairs; a scale bar in each view; the legend from the page's data.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('isopart-data').textContent);

  function decode(text, Type) {
    var binary = atob(text);
    var bytes = new Uint8Array(binary.length);
    for (var i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  function setAttribute(geometry, name, attribute) {
    if (geometry.setAttribute) geometry.setAttribute(name, attribute);
    else geometry.addAttribute(name, attribute);
  }

  function makeGeometry(mesh, colors) {
    var geometry = new THREE.BufferGeometry();
    setAttribute(geometry, 'position', new THREE.BufferAttribute(decode(mesh.positions, Float32Array), 3));
    setAttribute(geometry, 'color', new THREE.BufferAttribute(decode(colors, Uint8Array), 3, true));
    geometry.setIndex(new THREE.BufferAttribute(decode(mesh.triangles, Uint32Array), 1));
    geometry.computeVertexNormals();
    geometry.computeBoundingSphere();
    return geometry;
  }

  // A length for a scale bar of about `wanted` units: 1, 2 or 5 times a power of ten.
  function roundLength(wanted) {
    var step = Math.pow(10, Math.floor(Math.log(wanted) / Math.LN10));
    var length = step;
    [2, 5, 10].forEach(function (m) { if (m * step <= wanted) length = m * step; });
    return length;
  }

  function lengthText(value) {
    return String(Number(value.toPrecision(3)));
  }

  function View(canvas, scaleBar) {
    this.canvas = canvas;
    this.scaleBar = scaleBar;
    this.kappa = null;  // the scan's view: its scale over the hit's
    this.partner = null;
    this.labels = canvas.parentNode.querySelector('.labels');
    this.renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf6f6f6);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.5));
    var light = new THREE.DirectionalLight(0xffffff, 0.65);
    light.position.set(0.5, 0.8, 1);
    this.camera.add(light);
    this.scene.add(this.camera);
    this.controls = new THREE.OrbitControls(this.camera, canvas);
    this.controls.addEventListener('change', this.changed.bind(this));
    this.group = null;
    this.markers = [];
    this.ids = null;
    var self = this;
    canvas.addEventListener('pointermove', function (event) { self.pick(event); });
  }

  var following = false;
  View.prototype.changed = function () {
    this.render();
    if (this.partner && !following) {
      following = true;
      this.partner.follow(this);
      following = false;
    }
  };

  // Looks from the same direction as `other`, with the same up, keeping its own distance
  // and target.
  View.prototype.follow = function (other) {
    var direction = other.camera.position.clone().sub(other.controls.target).normalize();
    var distance = this.camera.position.distanceTo(this.controls.target);
    this.camera.position.copy(this.controls.target).addScaledVector(direction, distance);
    this.camera.up.copy(other.camera.up);
    this.camera.lookAt(this.controls.target);
    this.render();
  };

  // `turn`: a rotation (row by row) the mesh and its markers are shown turned by.
  View.prototype.show = function (mesh, colors, markers, side, turn) {
    if (this.group) this.scene.remove(this.group);
    this.group = new THREE.Group();
    var geometry = makeGeometry(mesh, colors);
    var rotation = new THREE.Matrix4();
    if (turn) {
      rotation.set(turn[0], turn[1], turn[2], 0, turn[3], turn[4], turn[5], 0,
                   turn[6], turn[7], turn[8], 0, 0, 0, 0, 1);
      (geometry.applyMatrix4 || geometry.applyMatrix).call(geometry, rotation);
      geometry.computeBoundingSphere();
    }
    var material = new THREE.MeshLambertMaterial({
      vertexColors: THREE.VertexColors !== undefined ? THREE.VertexColors : true,
      side: THREE.DoubleSide
    });
    this.surface = new THREE.Mesh(geometry, material);
    this.group.add(this.surface);
    this.ids = decode(mesh.ids, Int32Array);
    this.triangles = geometry.index.array;
    var sphere = geometry.boundingSphere;
    var radius = sphere.radius > 0 ? sphere.radius : 1;
    var ball = new THREE.SphereBufferGeometry(0.025 * radius, 12, 8);
    var dot = new THREE.MeshBasicMaterial({ color: 0x111111 });
    this.labels.innerHTML = '';
    this.markers = [];
    for (var i = 0; i < markers.length; ++i) {
      var p = markers[i][side];
      var marker = new THREE.Mesh(ball, dot);
      marker.position.set(p[0], p[1], p[2]).applyMatrix4(rotation);
      this.group.add(marker);
      var label = document.createElement('span');
      label.textContent = String(markers[i].number);
      label.title = 'file vertex ' + markers[i][side + '_vertex'];
      this.labels.appendChild(label);
      this.markers.push({ position: marker.position, label: label });
    }
    this.scene.add(this.group);
    this.camera.near = radius / 100;
    this.camera.far = radius * 100;
    this.camera.position.copy(sphere.center).add(new THREE.Vector3(0, 0, 3.9 * radius));
    this.camera.up.set(0, 1, 0);
    this.controls.target.copy(sphere.center);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.controls.saveState();
    this.render();
  };

  View.prototype.reset = function () {
    this.controls.reset();
    this.render();
  };

  View.prototype.render = function () {
    var width = this.canvas.clientWidth, height = this.canvas.clientHeight;
    if (this.canvas.width !== Math.floor(width * this.renderer.getPixelRatio()) ||
        this.canvas.height !== Math.floor(height * this.renderer.getPixelRatio())) {
      this.renderer.setSize(width, height, false);
      this.camera.aspect = width / Math.max(height, 1);
      this.camera.updateProjectionMatrix();
    }
    this.renderer.render(this.scene, this.camera);
    var projected = new THREE.Vector3();
    for (var i = 0; i < this.markers.length; ++i) {
      projected.copy(this.markers[i].position).project(this.camera);
      var label = this.markers[i].label;
      label.style.left = ((projected.x + 1) / 2 * width) + 'px';
      label.style.top = ((1 - projected.y) / 2 * height) + 'px';
      label.style.display = projected.z < 1 ? '' : 'none';
    }
    this.updateScale(height);
  };

  // A bar of a round length of about 90 pixels at the depth of the orbit's target.
  View.prototype.updateScale = function (height) {
    if (!this.scaleBar || !this.surface) return;
    var distance = this.camera.position.distanceTo(this.controls.target);
    var visible = 2 * distance * Math.tan(this.camera.fov * Math.PI / 360);
    var perPixel = visible / Math.max(height, 1);
    var length = roundLength(90 * perPixel);
    this.scaleBar.querySelector('.bar').style.width = (length / perPixel).toFixed(1) + 'px';
    var text = lengthText(length) + ' units';
    if (this.kappa) text += ' (' + lengthText(length / this.kappa) + ' at the hit\'s scale)';
    this.scaleBar.querySelector('.length').textContent = text;
  };

  // The file vertex id of the displayed vertex nearest the pointer's surface point.
  View.prototype.pick = function (event) {
    if (!this.surface) return;
    var box = this.canvas.getBoundingClientRect();
    var pointer = new THREE.Vector2((event.clientX - box.left) / box.width * 2 - 1,
                                    -(event.clientY - box.top) / box.height * 2 + 1);
    var raycaster = new THREE.Raycaster();
    raycaster.setFromCamera(pointer, this.camera);
    var hits = raycaster.intersectObject(this.surface);
    if (hits.length === 0 || !hits[0].face) return;
    var face = hits[0].face, positions = this.surface.geometry.attributes.position;
    var best = face.a, bestDistance = Infinity;
    [face.a, face.b, face.c].forEach(function (v) {
      var d = new THREE.Vector3().fromBufferAttribute(positions, v).distanceTo(hits[0].point);
      if (d < bestDistance) { bestDistance = d; best = v; }
    });
    document.getElementById('readout').textContent =
      (this === views.scan ? 'scan' : 'hit') + ': file vertex ' + this.ids[best];
  };

  function describeMesh(mesh) {
    var text = mesh.vertices + ' vertices, ' + mesh.faces + ' faces';
    if (mesh.shown_faces < mesh.faces) text += ' (shown decimated to ' + mesh.shown_faces + ' faces)';
    return text;
  }

  document.title = data.title;
  document.getElementById('title').textContent = data.title;
  var notes = document.getElementById('notes');
  data.notes.forEach(function (line) {
    var p = document.createElement('div');
    p.textContent = line;
    notes.appendChild(p);
  });
  var legend = document.getElementById('legend');
  (data.legend || []).forEach(function (entry) {
    var item = document.createElement('li');
    var swatch = document.createElement('span');
    swatch.className = 'swatch ' + entry.swatch;
    if (entry.swatch === 'marker') swatch.textContent = '1';
    item.appendChild(swatch);
    item.appendChild(document.createTextNode(entry.text));
    legend.appendChild(item);
  });

  var views = {
    scan: new View(document.getElementById('scan-canvas'), document.getElementById('scan-scale')),
    hit: new View(document.getElementById('hit-canvas'), document.getElementById('hit-scale'))
  };
  views.scan.partner = views.hit;
  views.hit.partner = views.scan;
  window.isopartViews = views;  // for the browser test

  var table = document.getElementById('hits');
  var rows = [];
  function select(index) {
    var hit = data.hits[index];
    rows.forEach(function (row, i) { row.className = i === index ? 'selected' : ''; });
    views.scan.kappa = hit.kappa;
    views.scan.show(data.scan, hit.scan_colors, hit.markers, 'scan', hit.scan_turn);
    views.hit.show(hit.mesh, hit.colors, hit.markers, 'hit', null);
    document.getElementById('scan-caption').textContent =
      'scan ' + data.scan_name + ': ' + describeMesh(data.scan) +
      ', coloured through the per-vertex map, turned to the hit';
    document.getElementById('hit-caption').textContent = hit.title + ': ' + describeMesh(hit.mesh);
  }
  if (data.hits.length > 0) {
    var head = table.createTHead().insertRow();
    data.hits[0].facts.forEach(function (fact) {
      var th = document.createElement('th');
      th.textContent = fact[0];
      head.appendChild(th);
    });
    var body = table.createTBody();
    data.hits.forEach(function (hit, index) {
      var row = body.insertRow();
      hit.facts.forEach(function (fact) { row.insertCell().textContent = fact[1]; });
      row.addEventListener('click', function () { select(index); });
      rows.push(row);
    });
    select(0);
  } else {
    notes.appendChild(document.createTextNode('No matched hit to show.'));
  }

  document.getElementById('reset').addEventListener('click', function () {
    views.scan.reset();
    views.hit.reset();
  });
  window.addEventListener('resize', function () {
    views.scan.render();
    views.hit.render();
  });
  document.body.setAttribute('data-rendered', String(data.hits.length));
})();
