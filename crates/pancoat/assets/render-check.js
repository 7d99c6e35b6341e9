window.addEventListener('load',function(){
var figs=document.querySelectorAll('figure.fig'),ok=0;figs.forEach(function(f){var good=true,n=0;
f.querySelectorAll('svg').forEach(function(s){n++;var b=s.getBoundingClientRect();if(!(b.width>0&&b.height>0))good=false;});
f.querySelectorAll('img').forEach(function(i){n++;if(!(i.complete&&i.naturalWidth>0))good=false;});
if(n==0)good=false;f.setAttribute('data-rendered',good?'yes':'no');if(good)ok++;});
document.getElementById('render-check').textContent='rendered '+ok+' of '+figs.length+' figures';});
